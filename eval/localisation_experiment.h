#ifndef SEMAP_EVAL_LOCALISATION_EXPERIMENT_H_
#define SEMAP_EVAL_LOCALISATION_EXPERIMENT_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "eval/experiment_output.h"

namespace semap::eval {

// Perception in any building (issue 12): how a second session is placed in the map the
// first one made, over simulated worlds x lasers x odometry error models x seeds and over
// real logs split in two; and how many tracks a session where nothing moves makes.
struct LocalisationOptions {
  std::vector<std::string> worlds = {"house", "hall", "corridor", "office"};
  std::vector<std::string> lasers = {"hokuyo", "sick"};
  std::vector<std::string> odometry = {"exact", "scale1", "scale3", "bias"};
  // Corrected CARMEN logs, each split into even and odd scans; `dense_logs` are scored on
  // frames within tolerance, `sparse_logs` (a frame every 1.5 m once split) on frames
  // placed within `placed_m`.
  std::vector<std::string> dense_logs = {"csail.log", "freiburg-079-corrected.log.gz", "intel-corrected.log.gz"};
  std::vector<std::string> sparse_logs = {"aces-corrected.log.gz", "fhw-corrected.log.gz"};
  std::string data_dir;
  uint64_t first_seed = 1;
  int seeds = 5;
  double laser_rate_hz = 8.0;
  int settle_frames = 50;          // the second session's first frames are not scored
  double tolerance_m = 0.10;       // a frame is placed right within this...
  double tolerance_rad = 0.0349;   // ...and 2 degrees
  double wrong_m = 0.5;            // a localised frame further off is a wrong placement
  double placed_m = 0.5;           // sparse logs: localised within this counts as tracked
  int threads = 2;
  // Also the table "localisation_frames": every frame of every case's second session,
  // with its truth and where it was placed (for finding where a case goes wrong).
  bool frame_table = false;
};

// Tables "localisation" (one row per case), "localisation_summary" (min and mean over
// seeds per world, laser and odometry model, and per log) and "localisation_empty"
// (long tracks where nothing moved), with `frame_table` "localisation_frames"; a plot of the error distribution per world and laser.
absl::StatusOr<std::vector<ExperimentOutput>> RunLocalisationExperiment(
    const LocalisationOptions& options, const std::function<void(const std::string&)>& progress);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_LOCALISATION_EXPERIMENT_H_
