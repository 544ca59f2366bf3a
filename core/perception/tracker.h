#ifndef SEMAP_CORE_PERCEPTION_TRACKER_H_
#define SEMAP_CORE_PERCEPTION_TRACKER_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"

namespace semap {

// Which detector saw a view.
enum class DetectionSource { kNovelty, kSegmentation, kRgbd };
std::string DetectionSourceName(DetectionSource source);

// One detection of one thing in one frame.
struct Detection {
  DetectionSource source = DetectionSource::kNovelty;
  std::vector<Eigen::Vector2d> points;  // map frame
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};

// A view of a tracked thing: what a detection saw, from where, when.
//
// A track's latest view keeps its points in `detection` as they came (it is matched,
// merged and described); once a newer view arrives the older one keeps them as floats
// from its centroid (`Keep`), which only the footprint and the own-motion check read.
// The views of the tracks open at once were the largest swing of the server's heap (20 MB
// of doubles, many with twice their size reserved); floats within a few metres of the
// centroid are a micrometre from the doubles.
struct TrackView {
  Detection detection;
  std::vector<Eigen::Vector2f> kept_offsets;  // from detection.centroid, once kept
  Pose2 map_from_robot;
  double time = 0.0;
  uint64_t sequence = 0;

  // Moves the points into kept_offsets, freeing detection.points.
  void Keep();
  std::size_t point_count() const { return detection.points.size() + kept_offsets.size(); }
  // Calls visit(point) for each point in the map frame, in the order they came.
  template <typename Visit>
  void ForEachPoint(Visit&& visit) const {
    for (const Eigen::Vector2d& p : detection.points) visit(p);
    for (const Eigen::Vector2f& o : kept_offsets) visit(Eigen::Vector2d(detection.centroid + o.cast<double>()));
  }
};

// The thesis's "tracker" (3.4.5): every view of one thing from its first detection until
// it is lost.
struct Track {
  uint64_t id = 0;
  std::vector<TrackView> views;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // of the latest view
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s, smoothed over views
  double last_time = 0.0;
};

// Threshold tracking, thesis 3.4.5: a detection joins the closest live track within the
// distance threshold, or starts a new track; a track ends when it has not been seen for
// the timeout. Detections of every source (novelty, segmentation, later RGB-D) feed the
// same tracks.
//
// "Closest" is read as the gap between point sets (the nearest pair of points of the
// detection and of the track's latest view), not between centroids: a large object often
// comes as two or three clusters (novelty clusters have a 0.5 m radius), and its centroid
// jumps between them, which split one object into several tracks when compared by
// centroid. The latest view is first moved by the track's velocity to the detection's
// time, so a walking person missed for a few scans is still found. All detections a track
// gets in one frame become one view.
class Tracker {
 public:
  struct Options {
    // Largest gap between a detection and a track's latest view (gd_semnav compared
    // centroids within 0.35-0.5 m); a person walking 1 m/s moves 2.5 cm per 40 Hz scan.
    double max_distance_m = 0.5;
    double timeout_s = 2.0;       // gd_semnav: 2 s
    // ... or for this many of the session's frames (sequence numbers), whatever the robot's
    // clock says: a clock that stands still must not keep tracks open forever. At 40 Hz,
    // 5 s; the timeout in seconds ends them first at any usual rate.
    uint64_t timeout_frames = 200;
    // A track ends once it has this many views (the thing, if still seen, starts a new
    // one): a robot parked in front of a chair must not grow one track without bound.
    // At 40 Hz, 75 s of views; the longest tracks of the days scenario have a few hundred.
    std::size_t max_views = 3000;
    // The first track's id: a session's laser and camera trackers number their tracks in
    // ranges of their own, so that one id names one track.
    uint64_t first_id = 1;
  };

  struct Update {
    std::vector<uint64_t> assigned;  // track id for each detection, in order
    std::vector<uint64_t> updated;   // tracks that got a view in this frame
    std::vector<uint64_t> started;
    std::vector<Track> ended;
  };

  explicit Tracker(const Options& options) : options_(options), next_id_(options.first_id) {}

  // Ends the tracks not seen within the timeout (seconds or frames) before `time` and
  // `sequence`, and the full ones (max_views), then assigns detections.
  Update Process(const std::vector<Detection>& detections, const Pose2& map_from_robot, double time,
                 uint64_t sequence);
  // The live track a camera's detection is of: the one whose latest view, moved by its
  // velocity to `time`, lies within max_distance_m of the detection (0: none). The track
  // is not changed: a camera view joins the track's model, not its laser views (what the
  // laser cannot see, a mug on a table, goes to a camera tracker of its own).
  uint64_t Attach(const Detection& detection, double time) const;
  // Ends every live track (at the end of a session).
  std::vector<Track> EndAll();

  const std::map<uint64_t, Track>& live() const { return live_; }
  // The sequence of the first view of the oldest live track; none when no track is live.
  std::optional<uint64_t> OldestLiveSequence() const;

  // The gap between two detections, the first moved by `shift`: their nearest pair of
  // points.
  static double Gap(const Detection& a, const Eigen::Vector2d& shift, const Detection& b);

 private:
  bool IsOver(const Track& track, double time, uint64_t sequence) const;

  Options options_;
  std::map<uint64_t, Track> live_;
  uint64_t next_id_;
};

}  // namespace semap

#endif  // SEMAP_CORE_PERCEPTION_TRACKER_H_
