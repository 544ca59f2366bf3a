#include "core/pipeline/site_pipeline.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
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

}  // namespace

SitePipeline::SitePipeline(std::string site_id, const Options& options)
    : site_id_(std::move(site_id)),
      options_(options),
      static_map_(options.static_map),
      distance_field_(options.distance_field),
      novelty_(options.novelty),
      segmenter_(options.segmenter),
      vocabulary_(options.vocabulary),
      learner_(options.learner) {}

void SitePipeline::CountRejection(const std::string& session_id) {
  auto it = sessions_.find(session_id);
  if (it == sessions_.end()) return;  // a session starts with its first accepted frame
  ++it->second.frames_rejected;
  dirty_sessions_.insert(session_id);
}

absl::StatusOr<FrameResult> SitePipeline::ProcessFrame(const SensorFrame& frame, double now) {
  auto session_it = sessions_.find(frame.session_id);
  auto reject = [&](absl::Status status) {
    CountRejection(frame.session_id);
    return status;
  };

  if (absl::Status valid = ValidateFrame(frame, options_.limits); !valid.ok()) return reject(valid);
  if (frame.site_id != site_id_) {
    return reject(absl::InvalidArgumentError(
        absl::StrCat("site_id is '", frame.site_id, "' but this stream feeds site '", site_id_, "'")));
  }
  if (session_it != sessions_.end()) {
    const SessionRecord& session = session_it->second;
    if (frame.sequence <= session.last_sequence) {
      return reject(absl::AlreadyExistsError(
          absl::StrCat("sequence ", frame.sequence, " is not after the last accepted sequence ",
                       session.last_sequence, " of session '", frame.session_id, "'")));
    }
    if (frame.timestamp < session.last_timestamp) {
      return reject(absl::InvalidArgumentError(
          absl::StrCat("timestamp ", frame.timestamp, " is before the previous frame's ",
                       session.last_timestamp, "; time must not go backwards within a session")));
    }
  }

  FrameResult result;
  result.sequence = frame.sequence;
  auto [perception_it, first_frame] = perception_.try_emplace(frame.session_id, options_);
  SessionPerception& perception = perception_it->second;
  // A session that begins on an empty map defines the map frame (thesis 3.4.2); any other
  // is localised in the static map before it may change it.
  if (first_frame && static_map_.grid().TileCount() == 0) perception.defines_map_frame = true;
  distance_field_.Update(static_map_.grid());
  if (perception.defines_map_frame) {
    result.map_from_robot = frame.odometry;
    result.placement = Placement::kOdometryAsMapFrame;
    result.confidence = 1.0;
  } else {
    if (free_cells_version_ != static_map_.grid().occupied_version()) {
      free_cells_ = FreeCellCentres(static_map_.grid());
      free_cells_version_ = static_map_.grid().occupied_version();
    }
    const Localiser::Estimate estimate =
        perception.localiser.Update(frame.odometry, frame.scan, distance_field_, free_cells_);
    result.confidence = estimate.score;
    result.placement = estimate.localised ? Placement::kLocalised : Placement::kNotLocalised;
    result.map_from_robot = estimate.map_from_odom * frame.odometry;
  }
  const Pose2 map_from_robot = result.map_from_robot;
  const bool placed = result.placement != Placement::kNotLocalised;
  // The map changes only under a confident placement.
  const bool confident = perception.defines_map_frame ||
                         (placed && result.confidence >= options_.localiser.localised_score);

  // Detection against the map as it stood before this scan.
  std::vector<Detection> detections;
  // Only where the map has seen something can a point contradict it: beyond the mapped
  // area everything would be "novel" (an empty map makes every point an outlier).
  std::vector<Eigen::Vector2d> endpoints;
  if (placed) {
    for (const Eigen::Vector2d& end : ScanEndpoints(frame.scan, map_from_robot)) {
      if (!std::isnan(static_map_.grid().LogOdds(static_map_.grid().CellOf(end)))) endpoints.push_back(end);
    }
  }
  auto centroid = [](const std::vector<Eigen::Vector2d>& points) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : points) sum += p;
    return points.empty() ? sum : Eigen::Vector2d(sum / static_cast<double>(points.size()));
  };
  for (PointCluster& c : novelty_.Detect(distance_field_, endpoints)) {
    const Eigen::Vector2d mean = centroid(c.points);
    detections.push_back({DetectionSource::kNovelty, std::move(c.points), mean});
  }
  if (placed) {
    for (ScanSegment& s : segmenter_.Segment(frame.scan, map_from_robot)) {
      const Eigen::Vector2d mean = centroid(s.points);
      detections.push_back({DetectionSource::kSegmentation, std::move(s.points), mean});
    }
  }
  Tracker::Update update = perception.tracker.Process(detections, map_from_robot, frame.timestamp, frame.sequence);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    result.detections.push_back({std::move(detections[i]), update.assigned[i]});
  }
  // Each track that got a view is described, and its graph-of-views grows (thesis 5.3).
  const Pose2 robot_from_map = map_from_robot.Inverse();
  for (uint64_t id : update.updated) {
    const std::vector<Eigen::Vector2d> outline =
        InScanOrder(perception.tracker.live().at(id).views.back().detection.points, robot_from_map);
    perception.modeller.AddView(id, vocabulary_.Learn(outline), centroid(outline));
  }
  for (const Track& ended : update.ended) {
    std::optional<TrackModel> model = perception.modeller.Finish(ended.id);
    if (!model) continue;
    // One learning step per ended track (thesis Algorithm 8).
    if (model->views >= options_.min_views_to_learn) {
      Observation observation;
      observation.graph = model->graph;
      observation.length = model->views;
      observation.session_id = frame.session_id;
      observation.track_id = ended.id;
      observation.started_at = ended.views.empty() ? ended.last_time : ended.views.front().time;
      observation.ended_at = ended.last_time;
      result.learned.emplace_back(ended.id, learner_.Learn(observation));
    }
    result.models_ended.push_back(std::move(*model));
  }
  result.tracks_started = std::move(update.started);
  result.tracks_ended = std::move(update.ended);

  if (confident) static_map_.InsertScan(map_from_robot, frame.scan);

  if (session_it == sessions_.end()) {
    SessionRecord fresh;
    fresh.session_id = frame.session_id;
    fresh.robot_id = frame.robot_id;
    fresh.started_at = now;
    session_it = sessions_.emplace(frame.session_id, std::move(fresh)).first;
  }
  SessionRecord& session = session_it->second;
  ++session.frames_accepted;
  session.last_sequence = frame.sequence;
  session.last_timestamp = frame.timestamp;
  session.last_frame_at = now;
  dirty_sessions_.insert(frame.session_id);
  return result;
}

const GraphOfViews* SitePipeline::TrackGraph(const std::string& session_id, uint64_t track_id) const {
  auto it = perception_.find(session_id);
  return it == perception_.end() ? nullptr : it->second.modeller.Graph(track_id);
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
