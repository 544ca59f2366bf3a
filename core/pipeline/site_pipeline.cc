#include "core/pipeline/site_pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/geometry/motion_step.h"
#include "core/sensors/scan_points.h"

namespace semap {
namespace {

// A view's points in the robot's frame, in the order the laser swept them and without the
// duplicates a view merged from both detectors holds: the descriptors follow the outline.
std::vector<Eigen::Vector2d> InScanOrder(const std::vector<Eigen::Vector2d>& map_points, const Pose2& robot_from_map) {
  std::vector<std::pair<double, Eigen::Vector2d>> by_bearing;
  by_bearing.reserve(map_points.size());
  for (const Eigen::Vector2d& p : map_points) {
    const Eigen::Vector2d r = robot_from_map * p;
    by_bearing.emplace_back(std::atan2(r.y(), r.x()), r);
  }
  std::sort(by_bearing.begin(), by_bearing.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector2d> outline;
  for (const auto& [bearing, p] : by_bearing) {
    if (outline.empty() || (outline.back() - p).squaredNorm() > 1e-8) outline.push_back(p);
  }
  return outline;
}

Eigen::Vector2d Centroid(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) sum += p;
  return points.empty() ? sum : Eigen::Vector2d(sum / static_cast<double>(points.size()));
}

}  // namespace

DistanceField::Options SitePipeline::FieldOptions(const Options& options) {
  DistanceField::Options field = options.distance_field;
  // The sessions' localisers score poses on this field: it keeps their likelihoods.
  field.likelihood_sigma_m = options.localiser.likelihood_sigma_m;
  return field;
}

SitePipeline::SitePipeline(std::string site_id, const Options& options)
    : site_id_(std::move(site_id)),
      options_(options),
      static_map_(options.static_map),
      distance_field_(FieldOptions(options)),
      novelty_(options.novelty),
      segmenter_(options.segmenter),
      vocabulary_(options.vocabulary),
      rgbd_vocabulary_(options.rgbd_vocabulary),
      learning_({options.learner, options.objects, options.refine}),
      rgbd_worker_(options.rgbd),
      robot_pose_check_(PoseCheckOptions(options)) {}

RobotPoseCheck::Options SitePipeline::PoseCheckOptions(const Options& options) {
  RobotPoseCheck::Options check = options.robot_pose_check;
  // A given pose must meet the bar the service's own placements meet.
  check.fits_score = options.localiser.localised_score;
  return check;
}

void SitePipeline::CountRejection(const std::string& session_id) {
  auto it = sessions_.find(session_id);
  if (it == sessions_.end()) return;  // a session starts with its first accepted frame
  ++it->second.frames_rejected;
  dirty_sessions_.insert(session_id);
}

absl::StatusOr<FrameResult> SitePipeline::ProcessFrame(const SensorFrame& frame, double now) {
  if (absl::Status admitted = AdmitFrame(frame); !admitted.ok()) {
    CountRejection(frame.session_id);
    return admitted;
  }
  ++stage_times_.frames;
  FrameResult result;
  result.sequence = frame.sequence;
  // Admitted at or before the session's last accepted frame: a replay (MayReplay).
  if (auto session = sessions_.find(frame.session_id); session != sessions_.end()) {
    result.replayed = frame.sequence <= session->second.last_sequence;
  }
  auto [perception_it, first_frame] = perception_.try_emplace(frame.session_id, options_);
  SessionPerception& perception = perception_it->second;
  if (first_frame) StartPerception(frame.session_id, perception, &frame);
  {
    StageTimer timer(stage_times_, PipelineStage::kDistanceField);
    distance_field_.Update(static_map_.grid());
  }
  {
    StageTimer timer(stage_times_, PipelineStage::kPlace);
    Place(perception, frame, result);
  }
  {
    StageTimer timer(stage_times_, PipelineStage::kRgbdAttach);
    AttachRgbdViews(perception, result);  // before the tracker ends tracks: late camera views still count
  }
  std::vector<Detection> detections;
  {
    StageTimer timer(stage_times_, PipelineStage::kDetect);
    detections = Detect(frame, result);
  }
  std::vector<Track> ended = TrackAndDescribe(perception, std::move(detections), frame, result);
  for (Track& track : EndCameraTracks(perception, frame)) ended.push_back(std::move(track));
  {
    StageTimer timer(stage_times_, PipelineStage::kLearn);
    LearnEndedTracks(perception, frame.session_id, std::move(ended), now, result);
  }
  {
    StageTimer timer(stage_times_, PipelineStage::kRgbdSubmit);
    SubmitRgbd(perception, frame, result);
  }
  if (!result.replayed) UpdateMap(perception, frame, now, result);  // it changed the map before the restart
  StageTimer timer(stage_times_, PipelineStage::kBook);
  BookSession(perception, frame, result, now);
  return result;
}

absl::Status SitePipeline::AdmitFrame(const SensorFrame& frame) {
  StageTimer timer(stage_times_, PipelineStage::kCheck);
  if (absl::Status valid = CheckFrame(frame); !valid.ok()) return valid;
  if (absl::Status within = CheckMapExtent(frame); !within.ok()) return within;
  if (!perception_.contains(frame.session_id) && perception_.size() >= options_.max_sessions_with_state) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "site '", site_id_, "' is perceiving for ", perception_.size(), " sessions, the most it holds at once; a session "
        "silent for ", options_.forget_session_state_s, " s gives its place up"));
  }
  return absl::OkStatus();
}

void SitePipeline::UpdateMap(SessionPerception& perception, const SensorFrame& frame, double now,
                             FrameResult& result) {
  // The map changes only under a confident placement, and after detection: what this scan
  // saw is compared with the map as it stood before it.
  if (!frame.scan || !Perceives(result)) return;
  const bool confident = result.confidence >= options_.localiser.localised_score;
  if (perception.defines_map_frame || confident) {
    StageTimer timer(stage_times_, PipelineStage::kLookAround);
    result.object_events = mutable_objects().LookAround(*frame.scan, result.map_from_robot, now);
  }
  StageTimer timer(stage_times_, PipelineStage::kMapInsert);
  if (perception.defines_map_frame) {
    static_map_.InsertScan(result.map_from_robot, *frame.scan);
  } else if (confident && DueToExtendMap(perception, result.map_from_robot, frame.timestamp)) {
    static_map_.InsertLocalisedScan(result.map_from_robot, *frame.scan);
    perception.last_mapped_pose = result.map_from_robot;
    perception.last_mapped_time = frame.timestamp;
  }
}

bool SitePipeline::DueToExtendMap(const SessionPerception& perception, const Pose2& map_from_robot,
                                  double timestamp) const {
  if (!perception.last_mapped_pose) return true;
  return MovedAtLeast(*perception.last_mapped_pose, map_from_robot, options_.localised_map_step_m,
                      options_.localised_map_step_rad) ||
         timestamp - perception.last_mapped_time >= options_.localised_map_every_s;
}

void SitePipeline::StartPerception(const std::string& session_id, SessionPerception& perception,
                                   const SensorFrame* first) {
  const bool gives_pose = first != nullptr && first->map_pose;
  auto known = sessions_.find(session_id);
  if (known == sessions_.end()) {
    // A session that begins on an empty map defines the map frame (thesis 3.4.2); any
    // other is localised in the static map before it may change it. A camera-only frame
    // without a pose has nothing to define it with.
    const bool placeable = first != nullptr && (first->scan || gives_pose);
    perception.defines_map_frame = static_map_.grid().TileCount() == 0 && placeable;
    perception.poses_define_map = perception.defines_map_frame && gives_pose;
    return;
  }
  // A session seen before (the server restarted, its stream was cut, or its state was
  // forgotten while it was silent) goes on as it was: the defining session keeps its
  // role, a placed one starts from its last placement.
  const SessionRecord& record = known->second;
  perception.defines_map_frame = record.defines_map_frame;
  // Not stored: a defining session resumed with a pose is taken to have given poses all along.
  perception.poses_define_map = record.defines_map_frame && gives_pose;
  if (record.placed && record.tracking) {
    perception.localiser.ResumeTracking(record.map_from_odom);
  } else if (record.placed) {
    perception.localiser.SetGuess(record.map_from_odom);
  }
  if (record.replay_from != 0 && record.replay_from <= record.last_sequence) {
    perception.replay_through = record.last_sequence;
  }
}

absl::Status SitePipeline::CheckFrame(const SensorFrame& frame) const {
  if (absl::Status valid = ValidateFrame(frame, options_.limits); !valid.ok()) return valid;
  if (frame.site_id != site_id_) {
    return absl::InvalidArgumentError(
        absl::StrCat("site_id is '", frame.site_id, "' but this stream feeds site '", site_id_, "'"));
  }
  auto session_it = sessions_.find(frame.session_id);
  if (session_it == sessions_.end()) return absl::OkStatus();
  const SessionRecord& session = session_it->second;
  if (frame.sequence <= session.last_sequence) {
    if (MayReplay(frame, session)) return absl::OkStatus();
    return absl::AlreadyExistsError(absl::StrCat("sequence ", frame.sequence,
                                                 " is not after the last accepted sequence ", session.last_sequence,
                                                 " of session '", frame.session_id, "'"));
  }
  if (frame.timestamp < session.last_timestamp) {
    return absl::InvalidArgumentError(absl::StrCat("timestamp ", frame.timestamp, " is before the previous frame's ",
                                                   session.last_timestamp,
                                                   "; time must not go backwards within a session"));
  }
  return absl::OkStatus();
}

bool SitePipeline::MayReplay(const SensorFrame& frame, const SessionRecord& session) const {
  if (session.replay_from == 0 || frame.sequence < session.replay_from) return false;
  if (frame.timestamp > session.last_timestamp) return false;  // not the frame that was stored
  auto it = perception_.find(frame.session_id);
  // No perception state yet: the session's first frame since the site was loaded, which
  // begins the replay (StartPerception). A session whose tracks were ended in this run
  // (its stream ended, it fell silent) has replay_from past last_sequence.
  if (it == perception_.end()) return true;
  const SessionPerception& perception = it->second;
  return frame.sequence <= perception.replay_through && frame.sequence > perception.last_sequence &&
         frame.timestamp >= perception.last_timestamp;
}

absl::Status SitePipeline::CheckMapExtent(const SensorFrame& frame) const {
  // Where the frame would be mapped, as its odometry and the session's placement so far
  // predict it: a session not yet placed maps nothing. (A placement this frame corrects
  // by a little can still not grow the map beyond its limit: StaticMap refuses that.)
  if (!frame.scan) return absl::OkStatus();  // maps nothing
  if (frame.map_pose) return static_map_.CheckExtent(frame.map_pose->map_from_robot, *frame.scan, "map_pose");
  auto it = perception_.find(frame.session_id);
  if (it == perception_.end()) {
    if (static_map_.grid().TileCount() != 0) return absl::OkStatus();
    return static_map_.CheckExtent(frame.odometry, *frame.scan, "odometry");
  }
  if (const std::optional<Pose2>& given = it->second.robot_map_from_odom) {
    return static_map_.CheckExtent(*given * frame.odometry, *frame.scan, "odometry");  // placed from it
  }
  const Localiser::Estimate& estimate = it->second.localiser.estimate();
  if (!it->second.defines_map_frame && !estimate.localised) return absl::OkStatus();
  return static_map_.CheckExtent(estimate.map_from_odom * frame.odometry, *frame.scan, "odometry");
}

bool SitePipeline::KnownFree(const Eigen::Vector2d& point) const {
  const OccupancyGrid& grid = static_map_.grid();
  const CellIndex cell = grid.CellOf(point);
  return grid.State(cell) == CellState::kFree && grid.ReturnShare(cell) < options_.structure_return_share;
}

bool SitePipeline::MostlyOnKnownFree(const std::vector<Eigen::Vector2d>& points) const {
  return MostlyOffTheMap(points, /*with_laser=*/true);
}

bool SitePipeline::MostlyOffTheMap(const std::vector<Eigen::Vector2d>& points, bool with_laser) const {
  const OccupancyGrid& grid = static_map_.grid();
  const auto off = std::count_if(points.begin(), points.end(), [&](const Eigen::Vector2d& p) {
    return KnownFree(p) || (!with_laser && grid.State(grid.CellOf(p)) == CellState::kUnknown);
  });
  return static_cast<double>(off) >= options_.segment_min_free_share * static_cast<double>(points.size());
}

std::vector<Detection> SitePipeline::Detect(const SensorFrame& frame, const FrameResult& result) {
  std::vector<Detection> detections;
  if (!frame.scan || !Perceives(result)) return detections;
  const LaserScan& scan = *frame.scan;
  // Only what moved is novel. Algorithm 1 compares endpoints with the static map's
  // occupied cells, and the thesis's static map holds as free the cells "seen at least
  // one time as free": we read its outliers as the endpoints that fall on such cells. A
  // cell the map has not observed (a wall seen for the first time, in the session that
  // defines the map or on new ground) is no evidence of anything; it is structure until
  // shown otherwise, and so is a cell locked free that returned in a good share of the
  // scans that saw it (a thin panel, seen edge-on and face-on). The map is as it stood
  // before this scan.
  const OccupancyGrid& grid = static_map_.grid();
  auto known_free = [this](const Eigen::Vector2d& p) { return KnownFree(p); };
  std::vector<Eigen::Vector2d> endpoints;
  for (const Eigen::Vector2d& end : ScanEndpoints(scan, result.map_from_robot)) {
    if (!std::isnan(grid.LogOdds(grid.CellOf(end)))) endpoints.push_back(end);
  }
  for (PointCluster& c : novelty_.Detect(distance_field_, endpoints, known_free)) {
    const Eigen::Vector2d mean = Centroid(c.points);
    detections.push_back({DetectionSource::kNovelty, std::move(c.points), mean});
  }
  // Segmentation finds things whatever the map holds (thesis 3.4.4), so it would take the
  // map's own pillars and furniture for objects: a segment counts only where most of its
  // points stand on cells known free.
  for (ScanSegment& s : segmenter_.Segment(scan, result.map_from_robot)) {
    if (!MostlyOnKnownFree(s.points)) continue;
    const Eigen::Vector2d mean = Centroid(s.points);
    detections.push_back({DetectionSource::kSegmentation, std::move(s.points), mean});
  }
  return detections;
}

std::vector<Track> SitePipeline::TrackAndDescribe(SessionPerception& perception, std::vector<Detection> detections,
                                                  const SensorFrame& frame, FrameResult& result) {
  Tracker::Update update;
  {
    StageTimer timer(stage_times_, PipelineStage::kTrack);
    update = perception.tracker.Process(detections, result.map_from_robot, frame.timestamp, frame.sequence);
  }
  for (std::size_t i = 0; i < detections.size(); ++i) {
    result.detections.push_back({std::move(detections[i]), update.assigned[i]});
  }
  {
    // Each track that got a view is described, and its graph-of-views grows (thesis 5.3).
    StageTimer timer(stage_times_, PipelineStage::kDescribe);
    const Pose2 robot_from_map = result.map_from_robot.Inverse();
    for (uint64_t id : update.updated) {
      const std::vector<Eigen::Vector2d> outline =
          InScanOrder(perception.tracker.live().at(id).views.back().detection.points, robot_from_map);
      perception.modeller.AddView(id, vocabulary_.Learn(outline), Centroid(outline));
    }
  }
  {
    StageTimer timer(stage_times_, PipelineStage::kRecognise);
    RecogniseLiveTracks(perception, update.updated, result);
  }
  // After the camera's: AttachRgbdViews may have started camera tracks in this frame.
  result.tracks_started.insert(result.tracks_started.end(), update.started.begin(), update.started.end());
  return std::move(update.ended);
}

void SitePipeline::RecogniseLiveTracks(const SessionPerception& perception, const std::vector<uint64_t>& updated,
                                       FrameResult& result) const {
  if (options_.provisional_every_views <= 0) return;
  for (uint64_t id : updated) {
    const int views = static_cast<int>(perception.tracker.live().at(id).views.size());
    if (views % options_.provisional_every_views != 0) continue;
    const GraphOfViews* graph = perception.modeller.Graph(id);
    if (graph == nullptr) continue;
    const std::vector<ObjectMemory::Match> best = objects().Recognise(*graph, 1);
    ProvisionalRecognition r{id, 0, 0.0, views};
    if (!best.empty()) {
      r.object = best.front().object;
      r.score = best.front().inclusion;
    }
    result.provisional.push_back(r);
  }
}

void SitePipeline::LearnEndedTracks(SessionPerception& perception, const std::string& session_id,
                                    std::vector<Track> ended, double now, FrameResult& result) {
  for (const Track& track : ended) {
    Standing standing;
    if (auto tally = perception.standings.find(track.id); tally != perception.standings.end()) {
      standing = tally->second.Summary();
      perception.standings.erase(tally);
    }
    std::optional<TrackModel> model = perception.modeller.Finish(track.id);
    if (!model) continue;
    const bool camera_track = track.id >= kFirstCameraTrackId;
    const int views = camera_track ? static_cast<int>(track.views.size()) : model->views;
    if (views >= options_.min_views_to_learn && !result.replayed) {
      result.learned.push_back(LearnTrack(track, *model, standing, session_id, now));
    }
    result.models_ended.push_back(std::move(*model));
  }
  for (Track& track : ended) result.tracks_ended.push_back(std::move(track));
}

// One learning step per ended track (thesis Algorithm 8), then the object memory follows
// what the learner changed and books the sighting.
LearnedTrack SitePipeline::LearnTrack(const Track& track, const TrackModel& model, const Standing& standing,
                                      const std::string& session_id, double now) {
  Observation observation;
  observation.graph = model.graph;
  observation.length = model.views;
  observation.session_id = session_id;
  observation.track_id = track.id;
  observation.started_at = track.views.empty() ? track.last_time : track.views.front().time;
  observation.ended_at = track.last_time;
  ObjectMemory::Where where;
  where.known = !track.views.empty();
  where.position = Footprint(track, distance_field_, options_.footprint);
  where.moving = MovesOnItsOwn(track, distance_field_, options_.own_motion);
  where.seen_from = SidesSeen(track, where.position);
  where.standing = standing;
  where.session_id = session_id;
  where.track_id = track.id;
  where.robot_time = track.last_time;
  where.now = now;
  ObjectLearning::Learned step = learning_.Learn(std::move(observation), where);
  return {track.id, std::move(step.learned), std::move(step.object)};
}

ViewSectors SitePipeline::SidesSeen(const Track& track, const Eigen::Vector2d& footprint) const {
  std::vector<Eigen::Vector2d> robot;
  robot.reserve(track.views.size());
  for (const TrackView& view : track.views) robot.push_back(view.map_from_robot.translation());
  return SectorsSeenFrom(footprint, robot, options_.side_min_distance_m);
}

void SitePipeline::BookSession(SessionPerception& perception, const SensorFrame& frame,
                               const FrameResult& result, double now) {
  perception.last_sequence = frame.sequence;
  perception.last_timestamp = frame.timestamp;
  perception.last_fed_at = now;
  if (result.replayed) return;  // booked before the restart
  auto [it, fresh] = sessions_.try_emplace(frame.session_id);
  SessionRecord& session = it->second;
  if (fresh) {
    session.session_id = frame.session_id;
    session.robot_id = frame.robot_id;
    session.started_at = now;
  }
  ++session.frames_accepted;
  session.last_sequence = frame.sequence;
  session.last_timestamp = frame.timestamp;
  session.last_frame_at = now;
  session.defines_map_frame = perception.defines_map_frame;
  // A pose the scan contradicts or cannot confirm is no placement to resume from.
  session.tracking = Perceives(result);
  if (session.tracking) {
    session.placed = true;
    session.map_from_odom = result.map_from_robot * frame.odometry.Inverse();
  }
  session.replay_from = OldestLiveSequence(perception).value_or(frame.sequence + 1);
  dirty_sessions_.insert(frame.session_id);
}

FrameResult SitePipeline::EndSessionTracks(const std::string& session_id, double now) {
  FrameResult result;
  auto it = perception_.find(session_id);
  if (it == perception_.end()) return result;
  SessionPerception& perception = it->second;
  auto session = sessions_.find(session_id);
  if (session != sessions_.end()) result.sequence = session->second.last_sequence;
  // The stream's last camera frames join their tracks before the tracks end.
  rgbd_worker_.WaitIdle();
  AttachRgbdViews(perception, result);
  result.detections.clear();  // reported with no frame to carry them
  // A stream cut while it replayed leaves partial tracks (some of their things' tracks
  // ended before the restart and were learned then): they end unlearned, and the state
  // starts afresh so that the next stream replays from the same frame.
  result.replayed = perception.last_sequence < perception.replay_through;
  std::vector<Track> ended = perception.tracker.EndAll();
  for (Track& track : std::move(perception.camera_ended)) ended.push_back(std::move(track));
  perception.camera_ended.clear();
  for (Track& track : perception.camera_tracker.EndAll()) ended.push_back(std::move(track));
  LearnEndedTracks(perception, session_id, std::move(ended), now, result);
  if (result.replayed) {
    perception = SessionPerception(options_);
    StartPerception(session_id, perception, nullptr);
  } else if (session != sessions_.end()) {
    // Nothing open is left to rebuild after a restart: the tracks were learned now.
    session->second.replay_from = session->second.last_sequence + 1;
    dirty_sessions_.insert(session_id);
  }
  return result;
}

std::vector<std::pair<std::string, FrameResult>> SitePipeline::EndIdleSessionTracks(double now) {
  std::vector<std::pair<std::string, FrameResult>> ended;
  for (auto it = perception_.begin(); it != perception_.end();) {
    auto session = sessions_.find(it->first);
    // A replaying session is fed (last_fed_at) though its record's last frame is old.
    const double last_fed = std::max(it->second.last_fed_at,
                                     session == sessions_.end() ? 0.0 : session->second.last_frame_at);
    const double silent = session == sessions_.end() ? 0.0 : now - last_fed;
    if (HasOpenTracks(it->second) && silent > options_.tracker.timeout_s) {
      ended.emplace_back(it->first, EndSessionTracks(it->first, now));
    }
    if (!HasOpenTracks(it->second) && silent > options_.forget_session_state_s) {
      it = perception_.erase(it);
    } else {
      ++it;
    }
  }
  return ended;
}

const GraphOfViews* SitePipeline::TrackGraph(const std::string& session_id, uint64_t track_id) const {
  auto it = perception_.find(session_id);
  return it == perception_.end() ? nullptr : it->second.modeller.Graph(track_id);
}

std::set<std::string> SitePipeline::SessionsWithState() const {
  std::set<std::string> with_state;
  for (const auto& [id, perception] : perception_) with_state.insert(id);
  return with_state;
}

bool SitePipeline::ReplaysOnResume(const std::string& session_id) const {
  auto it = perception_.find(session_id);
  return it == perception_.end() || it->second.last_sequence < it->second.replay_through;
}

std::optional<uint64_t> SitePipeline::OldestLiveSequence(const SessionPerception& perception) {
  const std::optional<uint64_t> laser = perception.tracker.OldestLiveSequence();
  std::optional<uint64_t> camera = perception.camera_tracker.OldestLiveSequence();
  for (const Track& track : perception.camera_ended) {
    if (!track.views.empty() && (!camera || track.views.front().sequence < *camera)) camera = track.views.front().sequence;
  }
  if (!laser || !camera) return laser ? laser : camera;
  return std::min(*laser, *camera);
}

bool SitePipeline::HasOpenTracks() const {
  return std::any_of(perception_.begin(), perception_.end(),
                     [](const auto& entry) { return HasOpenTracks(entry.second); });
}

void SitePipeline::ForgetSessions(const std::vector<std::string>& session_ids) {
  for (const std::string& id : session_ids) {
    if (perception_.contains(id)) continue;  // fed lately: its robot may be streaming
    sessions_.erase(id);
    dirty_sessions_.erase(id);
  }
}

void SitePipeline::RestoreSession(const SessionRecord& session) {
  sessions_[session.session_id] = session;
}

std::vector<SessionRecord> SitePipeline::DirtySessions() const {
  std::vector<SessionRecord> changed;
  for (const std::string& id : dirty_sessions_) changed.push_back(sessions_.at(id));
  return changed;
}

}  // namespace semap
