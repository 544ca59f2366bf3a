#ifndef SEMAP_EVAL_LOCALISATION_CASES_H_
#define SEMAP_EVAL_LOCALISATION_CASES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/pose2.h"
#include "core/mapping/occupancy_grid.h"
#include "core/sensors/sensor_frame.h"

namespace semap::eval {

// One frame of a session with where the robot really was (map frame).
struct TruthFrame {
  SensorFrame frame;
  Pose2 truth;
};

// Two sessions of one site: the first defines the map (exact poses), the second is to
// be localised in it.
struct SessionPair {
  std::vector<TruthFrame> first;
  std::vector<TruthFrame> second;
};

// How one second session was placed, frame by frame.
struct PlacementTrace {
  struct Frame {
    bool localised = false;
    double error_m = 0.0;    // of the placed pose against the truth; 0 when not localised
    double error_rad = 0.0;
    Pose2 truth;             // where the robot was
    Pose2 placed;            // where the pipeline put it, localised or not
    double score = 0.0;      // the localiser's match score
  };
  std::vector<Frame> frames;
  int long_tracks_first = 0;   // tracks of at least `long_track_views` views, first session
  int long_tracks_second = 0;  // ... and second
};

struct CaseOptions {
  double laser_rate_hz = 8.0;
  uint32_t long_track_views = 20;
  uint64_t seed = 1;
};

// The second session's odometry starts at a pose the localiser cannot know: the frames'
// odometry is moved by a rigid offset drawn from the seed.
Pose2 UnknownStart(uint64_t seed);

// A simulated world's days scenario, two runs: the first with exact odometry (the map),
// the second with `odometry` (a sim::OdometryByName name) from an unknown start.
// `empty`: no movable object and no person, so that nothing moves at all.
absl::StatusOr<SessionPair> SimulatedSessions(const std::string& world, const std::string& laser,
                                              const std::string& odometry, bool empty, const CaseOptions& options);

// A corrected CARMEN log split in two sessions: the even scans at their corrected poses
// (the map), the odd ones with odometry drifting from the corrected motion (3 % too long,
// 2 degrees of heading per metre, 1 % noise) from an unknown start.
absl::StatusOr<SessionPair> LogSessions(const std::string& path, const CaseOptions& options);

// Streams both sessions through one site's pipeline (its default options) and traces how
// the second was placed; a frame the pipeline rejects fails the case.
absl::StatusOr<PlacementTrace> RunSessions(const SessionPair& sessions, const CaseOptions& options);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_LOCALISATION_CASES_H_
