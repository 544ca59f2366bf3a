#ifndef SEMAP_CORE_PIPELINE_SITE_PIPELINE_H_
#define SEMAP_CORE_PIPELINE_SITE_PIPELINE_H_

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/pose2.h"
#include "core/localisation/localiser.h"
#include "core/localisation/robot_pose_check.h"
#include "core/mapping/distance_field.h"
#include "core/mapping/occupancy_grid.h"
#include "core/mapping/static_map.h"
#include "core/perception/footprint.h"
#include "core/perception/own_motion.h"
#include "core/perception/novelty_detector.h"
#include "core/perception/scan_segmenter.h"
#include "core/perception/tracker.h"
#include "core/learning/graph_clusterer.h"
#include "core/memory/object_learning.h"
#include "core/memory/object_memory.h"
#include "core/pipeline/rgbd_worker.h"
#include "core/pipeline/session_record.h"
#include "core/pipeline/stage_times.h"
#include "core/recognition/laser_vocabulary.h"
#include "core/recognition/rgbd_vocabulary.h"
#include "core/recognition/track_modeller.h"
#include "core/sensors/frame_validation.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// How a frame was placed in the map frame.
enum class Placement {
  // The session defined the map frame (it began on an empty map): its odometry frame is
  // the map frame (with SitePipeline::Options::match_defining_scans, each scan is
  // matched to the map built so far, correcting the odometry's drift).
  kOdometryAsMapFrame,
  // The localiser has placed the session's odometry frame in the static map.
  kLocalised,
  // The localiser has not converged: the frame has no map pose, and neither maps nor
  // detects anything.
  kNotLocalised,
  // The frame carried the robot's own pose in the map frame (SensorFrame::map_pose), or
  // came without a scan in a session that did: placed there (from the last given pose by
  // the odometry), and its scan checked against the map (FrameResult::robot_pose).
  kRobotPose,
};

// Camera tracks: numbered from 10^12 (a session's laser tracks never get that far), and
// a fifth of the laser tracker's default gap, since the camera tells apart a cup from the
// bottle beside it on a table (docs/results.md, camera tracks). The timeouts are the
// laser tracker's defaults.
inline constexpr uint64_t kFirstCameraTrackId = 1'000'000'000'000;
inline Tracker::Options CameraTrackerOptions() {
  Tracker::Options options;
  options.first_id = kFirstCameraTrackId;
  options.max_distance_m = 0.1;
  return options;
}

// A detection as the frame produced it, with the track it joined.
struct FrameDetection {
  Detection detection;
  uint64_t track_id = 0;
};

// What learning made of one ended track: the learner's step, and the object it ended in.
struct LearnedTrack {
  uint64_t track_id = 0;
  LearnResult learned;
  ObjectMemory::StepResult object;
};

// A live track's recognition so far (thesis Figure 3.14), every few views.
struct ProvisionalRecognition {
  uint64_t track_id = 0;
  ObjectId object = 0;  // 0: like nothing known yet
  double score = 0.0;   // inclusion of the track's model so far in the object's clusters
  int views = 0;
};

struct FrameResult {
  uint64_t sequence = 0;
  // A frame the site had stored before the server restarted, perceived again to rebuild
  // the tracks that were open then (SessionRecord::replay_from): it is tracked and
  // described, but neither maps, nor books, nor learns a track that ends in it (a track
  // ending before the restart was learned then).
  bool replayed = false;
  Pose2 map_from_robot;  // meaningful unless placement is kNotLocalised
  Placement placement = Placement::kOdometryAsMapFrame;
  double confidence = 0.0;  // the localiser's match score; 1 for the frame-defining session
  // kRobotPose: what the scan said of the robot's pose, and where it fits when it disagrees.
  RobotPoseVerdict robot_pose;
  std::vector<FrameDetection> detections;
  std::vector<uint64_t> tracks_started;
  std::vector<Track> tracks_ended;
  std::vector<TrackModel> models_ended;  // the graph-of-views of each ended track that had one
  // What learning made of each ended track's model.
  std::vector<LearnedTrack> learned;
  std::vector<ProvisionalRecognition> provisional;
  // What the scan showed the object memory besides learning: objects gone from their
  // places and reunited with where they turned up (MERGED).
  std::vector<ObjectEvent> object_events;
};

// The per-site processing of frames, in arrival order: one instance per site, called by
// one thread at a time (the server serialises a site's frames). It owns the site's map
// and session bookkeeping; persisting them is the caller's job, helped by the dirty sets.
class SitePipeline {
 public:
  struct Options {
    StaticMap::Options static_map;
    DistanceField::Options distance_field;
    NoveltyDetector::Options novelty;
    ScanSegmenter::Options segmenter;
    Tracker::Options tracker;
    Localiser::Options localiser;
    LaserVocabulary::Options vocabulary;
    // RGB-D frames: segmented and described on the worker (off the laser's path), their
    // views joined to the laser tracks they are of and their words to those tracks'
    // models (thesis 5.3). A session's camera frames are taken at most this often; 0
    // ignores them.
    RgbdWorker::Options rgbd;
    RgbdVocabulary::Options rgbd_vocabulary;
    double rgbd_rate_hz = 2.0;
    // The camera views standing on a surface (a table, a desk), which join no laser track
    // (a mug beside a chair is not the chair), are tracked on their own, in the map frame,
    // into camera tracks learned as laser tracks are (CameraTrackerOptions).
    Tracker::Options camera_tracker = CameraTrackerOptions();
    TrackModeller::Options modeller;
    // The object learner: graph clustering as the thesis writes it. Through the live
    // service on the days scenario the consolidating variant seems to converge (about one
    // object per real one) only because it unites everything into a few objects; as
    // written, fewer observations end in an object of another thing (semap-eval live,
    // docs/results.md).
    GraphClusterer::Options learner;
    // On: the session that defines the map matches each scan to the map built so far
    // before inserting it (Localiser::UpdateMapping). Wheel odometry drifts, and a map
    // drawn along it doubles its walls and, where they are seen again a few centimetres
    // off, erases them (the free lock): in the days scenario (2 % odometry noise) 2 m of
    // a wall went missing, and later sessions took the gap's far side for objects. But
    // with exact or SLAM-corrected poses the match on a half-built map does harm: wall
    // ends pull new ground back, and semap-eval localisation's corridor fell from 0.99
    // to 0.21 of frames placed, freiburg-079 to 0 (docs/results.md). Off by default, so
    // the poses sent are trusted; on for robots with plain wheel odometry.
    bool match_defining_scans = false;
    // A frame that gives the robot's own pose in the map frame is placed there, its scan
    // checked against the map (fits_score follows localiser.localised_score in the
    // constructor).
    RobotPoseCheck::Options robot_pose_check;
    // Shorter tracks are too partial to learn from: a laser track counts the views its
    // model kept (the view filter drops those that add nothing, thesis 4.3.4); a camera
    // track (2 a second, not 40) counts every view, since a camera standing still before a
    // thing keeps one view of it however long it looks, and would never learn it.
    int min_views_to_learn = 5;
    // A laser segment is a detection only if at least this share of its points falls on
    // cells the static map knows as free: the rest is the map's own structure.
    double segment_min_free_share = 0.5;
    // A free cell that returned in at least this share of the map-defining scans that saw
    // it is structure the free lock hid, not free space (OccupancyGrid::ReturnShare).
    double structure_return_share = 0.1;
    // A localised session's scan extends the map (StaticMap::InsertLocalisedScan) only once
    // the robot has moved this far or turned this much since its last one did, or this
    // long has passed: a motion filter, as Cartographer's before a scan enters a submap. At
    // 40 Hz the next scan sees a centimetre more, and a localised scan touches only cells
    // not yet known, a few beams' ends; yet finding them walks every cell of every beam,
    // half an office frame's time. The steps have the values of the defining session's
    // matching steps (Localiser::Options::mapping_step_m and _rad). The simulated robot
    // (0.3 m/s) passes them on every other frame at 8 Hz when driving straight, every frame
    // when turning. Not rebuilt by a replay after a restart (docs/reliability.md).
    double localised_map_step_m = 0.05;
    double localised_map_step_rad = 0.02;
    double localised_map_every_s = 1.0;
    ObjectMemory::Options objects;
    RefineOptions refine;  // refining with hindsight (core/memory/refinement.h)
    // A sighting's place: the footprint of the views since the thing last moved.
    FootprintOptions footprint;
    // Which tracks are of things that move on their own (people): kept apart.
    OwnMotionOptions own_motion;
    // A view taken from closer than this to a thing's middle says nothing of which side
    // was seen (the robot brushes past it); it is left out of the object's seen_from.
    double side_min_distance_m = 0.3;
    int provisional_every_views = 10;  // a live track is recognised this often
    // A session silent this long gives up its tracker, localiser and modeller (its tracks
    // were ended long before); if it comes back it starts from its last placement.
    double forget_session_state_s = 300.0;
    // Sessions that may hold perception state at once (a localiser's particles are
    // megabytes): a frame of one more is refused (RESOURCE_EXHAUSTED) until one is
    // forgotten. A building has a fleet of robots, not hundreds.
    std::size_t max_sessions_with_state = 64;
    FrameLimits limits;
  };

  SitePipeline(std::string site_id, const Options& options);
  SitePipeline(const SitePipeline&) = delete;
  SitePipeline& operator=(const SitePipeline&) = delete;

  // Validates the frame, checks it comes after its session's last one, looks for what
  // moved (novelty against the static map as it was, and segmentation), feeds the
  // session's tracker, and folds the scan into the static map. A rejected frame changes
  // nothing but its session's rejected count. A frame of a session restored from storage,
  // from its replay_from up to its last_sequence, is replayed (FrameResult::replayed).
  // `now` is the server clock (Unix seconds).
  absl::StatusOr<FrameResult> ProcessFrame(const SensorFrame& frame, double now);

  // Ends the session's open tracks and learns them, as when its stream ends (a stream cut
  // while it replays ends them unlearned: FrameResult::replayed, and the next stream
  // replays from the same frame). The result holds tracks_ended, models_ended and learned,
  // and tracks_started for camera tracks its last camera results started. Nothing for an
  // unknown session.
  FrameResult EndSessionTracks(const std::string& session_id, double now);
  // Ends the open tracks of every session that has sent nothing (server clock) for longer
  // than the tracker's timeout: a robot that stopped talking must not keep them open.
  // Sessions silent for forget_session_state_s also give up their perception state.
  std::vector<std::pair<std::string, FrameResult>> EndIdleSessionTracks(double now);

  // Counts a frame rejected before processing (e.g. unreadable on the wire) against its
  // session, if the session exists.
  void CountRejection(const std::string& session_id);

  const std::string& site_id() const { return site_id_; }
  const OccupancyGrid& grid() const { return static_map_.grid(); }
  OccupancyGrid& mutable_grid() { return static_map_.mutable_grid(); }
  const std::map<std::string, SessionRecord>& sessions() const { return sessions_; }
  // Sessions holding perception state (tracker, localiser, modeller) now.
  std::size_t sessions_with_state() const { return perception_.size(); }
  // The sessions holding perception state: fed within forget_session_state_s, or with
  // tracks open (never forgotten).
  std::set<std::string> SessionsWithState() const;
  // Whether any session has a track open.
  bool HasOpenTracks() const;
  // Whether a robot resuming the session now would have its stored frames from
  // replay_from replayed: this server has no perception state for it yet (it restarted or
  // loaded the site again), or a replay was cut. Otherwise it holds the session's tracks
  // and a robot resumes after the last stored frame.
  bool ReplaysOnResume(const std::string& session_id) const;
  // Forgets sessions' records (session_pruning.h); sessions with state are kept.
  void ForgetSessions(const std::vector<std::string>& session_ids);
  // The site's laser dictionaries.
  LaserVocabulary& vocabulary() { return vocabulary_; }
  const LaserVocabulary& vocabulary() const { return vocabulary_; }
  RgbdVocabulary& rgbd_vocabulary() { return rgbd_vocabulary_; }
  // Every dictionary of the site, laser then RGB-D: to persist.
  std::vector<OnlineDictionary*> dictionaries();
  // Puts back a stored dictionary of any type (LaserVocabulary::Restore's errors).
  absl::Status RestoreDictionary(OnlineDictionary dictionary);

  // The object learner's memory: to persist and restore.
  const ClusterMemory& learner_memory() const { return learning_.learner_memory(); }
  const GraphClusterer::Options& learner_options() const { return learning_.learner().options(); }
  void RestoreLearner(ClusterMemory memory) { learning_.RestoreLearner(std::move(memory)); }
  // The object memory: to query, name objects, persist and restore.
  // What the site's map takes in memory: its grid, distance field and likelihood table,
  // the part of a site that grows with the building (docs/reliability.md).
  std::size_t MapMemoryBytes() const {
    return static_map_.grid().MemoryBytes() + distance_field_.MemoryBytes();
  }
  const ObjectMemory& objects() const { return learning_.objects(); }
  ObjectMemory& mutable_objects() { return learning_.mutable_objects(); }
  // The learner and the object memory together (ObjectLearning::CheckInvariants).
  const ObjectLearning& learning() const { return learning_; }
  // Names an object (ObjectMemory::Label), and cuts any cluster that now holds two names.
  absl::StatusOr<std::vector<ObjectEvent>> LabelObject(ObjectId id, const std::string& label, double now) {
    return learning_.Label(id, label, now);
  }
  // Whether the learner's memory changed outside a frame (a naming) since last asked.
  bool TakeLearnerChanged() { return learning_.TakeLearnerChanged(); }
  // Refines the objects with hindsight (ObjectLearning::Refine).
  RefineResult Refine(double now) { return learning_.Refine(now); }
  // A person's answer to a question (ObjectLearning::Answer).
  absl::StatusOr<std::vector<ObjectEvent>> AnswerQuestion(const std::string& question_id, const std::string& answer,
                                                          double now) {
    return learning_.Answer(question_id, answer, now);
  }
  // The graph-of-views a live track of a session has grown so far, if any.
  const GraphOfViews* TrackGraph(const std::string& session_id, uint64_t track_id) const;

  // Time spent in each step of ProcessFrame, over every frame this pipeline processed.
  const StageTimes& stage_times() const { return stage_times_; }

  // Restoring state loaded from storage.
  void RestoreSession(const SessionRecord& session);
  // Sessions changed since they were last marked clean (once safely stored).
  std::vector<SessionRecord> DirtySessions() const;
  bool HasDirtySessions() const { return !dirty_sessions_.empty(); }
  void ClearDirtySessions() { dirty_sessions_.clear(); }

 private:
  const std::string site_id_;
  const Options options_;
  StaticMap static_map_;
  DistanceField distance_field_;
  NoveltyDetector novelty_;
  ScanSegmenter segmenter_;
  LaserVocabulary vocabulary_;  // shared by the sessions: a word means one thing site-wide
  RgbdVocabulary rgbd_vocabulary_;
  ObjectLearning learning_;
  // Per session: each has its own clock (tracks) and its own odometry frame (localiser).
  struct SessionPerception {
    explicit SessionPerception(const Options& options)
        : tracker(options.tracker), camera_tracker(options.camera_tracker), localiser(options.localiser),
          modeller(options.modeller) {}
    Tracker tracker;
    Tracker camera_tracker;  // the camera's views on no laser track
    // The heights and supports of the camera views each live track got.
    std::map<uint64_t, StandingTally> standings;
    // The camera's results for this session, taken during another session's frame.
    std::vector<RgbdWorker::Done> rgbd_waiting;
    // Camera tracks that ended as the camera's results were attached: learned in the
    // same frame, with the laser's.
    std::vector<Track> camera_ended;
    Localiser localiser;
    TrackModeller modeller;
    bool defines_map_frame = false;
    // The defining session's first frame gave the robot's pose: its poses make the map,
    // and are not checked against it (a session that began on its odometry and gives
    // poses later is checked).
    bool poses_define_map = false;
    double last_rgbd_time = -std::numeric_limits<double>::infinity();  // robot clock
    // Frames up to this one (the session's last stored when this state began) may be
    // replayed to rebuild the tracks a restart lost; 0: none.
    uint64_t replay_through = 0;
    uint64_t last_sequence = 0;  // the last frame this state perceived, replayed or not
    double last_timestamp = -std::numeric_limits<double>::infinity();
    double last_fed_at = 0.0;  // server clock: a replaying robot is not silent
    // Where and when (robot clock) this session's scan last extended the map, if one did.
    std::optional<Pose2> last_mapped_pose;
    double last_mapped_time = 0.0;
    // map_from_odom at the robot's last given pose (SensorFrame::map_pose), while its
    // frames give one: a frame without a pose is placed from it.
    std::optional<Pose2> robot_map_from_odom;
  };
  static RobotPoseCheck::Options PoseCheckOptions(const Options& options);
  // The options of the site's distance field, which the localisers' likelihoods need too.
  static DistanceField::Options FieldOptions(const Options& options);
  // The steps of ProcessFrame, in order.
  // CheckFrame, CheckMapExtent and the session limit: whether the frame may be processed.
  absl::Status AdmitFrame(const SensorFrame& frame);
  absl::Status CheckFrame(const SensorFrame& frame) const;
  // Whether a frame at or before its session's last accepted one may be replayed: the
  // session's tracks were open when it was stored, the frame is not before the oldest's
  // first, and this server has not perceived it yet.
  bool MayReplay(const SensorFrame& frame, const SessionRecord& session) const;
  // OUT_OF_RANGE if the frame would grow the map beyond StaticMap::Options::max_side_m.
  absl::Status CheckMapExtent(const SensorFrame& frame) const;
  void Place(SessionPerception& perception, const SensorFrame& frame, FrameResult& result);
  // Place's cases: at the pose the robot gave, checked against the map; a frame without
  // a scan, by its odometry from the session's placement; a scan localised.
  void PlaceAtRobotPose(SessionPerception& perception, const SensorFrame& frame, FrameResult& result);
  void PlaceByOdometry(SessionPerception& perception, const SensorFrame& frame, FrameResult& result);
  void Localise(SessionPerception& perception, const SensorFrame& frame, FrameResult& result);
  // Whether the frame is placed well enough to look for things in: placed, and not at a
  // robot's pose its scan contradicts or cannot confirm.
  static bool Perceives(const FrameResult& result);
  std::vector<Detection> Detect(const SensorFrame& frame, const FrameResult& result);
  std::vector<Track> TrackAndDescribe(SessionPerception& perception, std::vector<Detection> detections,
                                      const SensorFrame& frame, FrameResult& result);
  // RGB-D (site_pipeline_rgbd.cc): hands a camera frame to the worker when the session's
  // rate allows; joins the views the worker has described to their tracks.
  void SubmitRgbd(SessionPerception& perception, const SensorFrame& frame, const FrameResult& result);
  // The camera's results go to their sessions; the current session's views join its laser
  // tracks, or its camera's own tracks (whose ended ones wait in camera_ended). Another
  // session's wait for its own next frame, so that each stream hears of its own tracks.
  void AttachRgbdViews(SessionPerception& current, FrameResult& result);
  void AttachRgbdFrame(SessionPerception& perception, const RgbdWorker::Done& done, FrameResult& result);
  // The session's camera tracks that ended: those waiting, and those not seen within the
  // tracker's timeout before the frame.
  std::vector<Track> EndCameraTracks(SessionPerception& perception, const SensorFrame& frame);
  // A map point on a cell the static map knows as free (and that did not return in the
  // defining scans): where something new can stand.
  bool KnownFree(const Eigen::Vector2d& point) const;
  // Whether at least segment_min_free_share of the points are KnownFree: a laser segment
  // or camera view standing mostly on the map's structure is the map's, not a new thing.
  bool MostlyOnKnownFree(const std::vector<Eigen::Vector2d>& points) const;
  // The same for a camera view: of a frame without a laser scan, a point on a cell the
  // map has never seen counts too (no scan of this robot will map it: on a site no laser
  // has mapped, what the camera segments off the floor and the walls is a thing).
  bool MostlyOffTheMap(const std::vector<Eigen::Vector2d>& points, bool with_laser) const;
  // Learns the ended tracks' models, unless the frame is replayed (then their models are
  // only closed).
  void LearnEndedTracks(SessionPerception& perception, const std::string& session_id, std::vector<Track> ended,
                        double now, FrameResult& result);
  // The object memory's look around and the static map's update, under a placement the
  // localiser is confident of (or in the defining session).
  void UpdateMap(SessionPerception& perception, const SensorFrame& frame, double now, FrameResult& result);
  // Whether a localised session's scan at `map_from_robot` extends the map (the motion
  // filter of Options::localised_map_step_m).
  bool DueToExtendMap(const SessionPerception& perception, const Pose2& map_from_robot, double timestamp) const;
  // Books the frame to its session (a replayed one only to its perception state).
  void BookSession(SessionPerception& perception, const SensorFrame& frame, const FrameResult& result, double now);
  // A session's first frame since the pipeline was made (or since a cut replay reset its
  // state): its role, starting placement and the frames it may replay.
  // `first`: the frame that begins it, if any (a cut replay restarts the state without
  // one); a frame with neither a scan nor a pose cannot define a map frame on an empty site.
  void StartPerception(const std::string& session_id, SessionPerception& perception, const SensorFrame* first);
  void RecogniseLiveTracks(const SessionPerception& perception, const std::vector<uint64_t>& updated,
                           FrameResult& result) const;
  LearnedTrack LearnTrack(const Track& track, const TrackModel& model, const Standing& standing,
                          const std::string& session_id, double now);
  // A session's tracks, laser or camera, open or ended and not yet learned.
  static bool HasOpenTracks(const SessionPerception& perception) {
    return !perception.tracker.live().empty() || !perception.camera_tracker.live().empty() ||
           !perception.camera_ended.empty();
  }
  // The first frame of the session's oldest live track, laser or camera.
  static std::optional<uint64_t> OldestLiveSequence(const SessionPerception& perception);
  // The sides of the thing at `footprint` that the track's views were taken from.
  ViewSectors SidesSeen(const Track& track, const Eigen::Vector2d& footprint) const;

  std::map<std::string, SessionPerception> perception_;
  RgbdWorker rgbd_worker_;  // declared after perception_: destroyed (joined) first
  RobotPoseCheck robot_pose_check_;
  FreeCells free_cells_;  // for the localisers
  std::map<std::string, SessionRecord> sessions_;
  std::set<std::string> dirty_sessions_;
  StageTimes stage_times_;
};

}  // namespace semap

#endif  // SEMAP_CORE_PIPELINE_SITE_PIPELINE_H_
