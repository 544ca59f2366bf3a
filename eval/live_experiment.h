#ifndef SEMAP_EVAL_LIVE_EXPERIMENT_H_
#define SEMAP_EVAL_LIVE_EXPERIMENT_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "eval/experiment_output.h"

namespace semap::eval {

// The days scenario (thesis 3.5.2: runs with objects moved between them) streamed through
// a real semap-server over gRPC, one site per seed, and the object memory it builds
// scored against the simulator's truth.
struct LiveOptions {
  std::string server;      // host:port of a running semap-server
  // "days": the house toured daily, 8 things moved, one brought in and one taken away
  // between days, a person walking (thesis 3.5.2's scenario at house scale).
  // "thesis-live": the thesis's own live experiment (3.5.2, 6.4.1): one room with 8
  // objects, toured once per run, 4 of them moved between runs, nobody walking. The
  // thesis got 125 models into 16 clusters, 2 corrupted, over 8 trajectories.
  std::string scenario = "days";
  uint64_t first_seed = 1;
  int seeds = 5;
  int runs = 8;
  double laser_rate_hz = 8.0;
  // The robot's Kinect (thesis 5.4.1): frames per second sent beside the scans, 0 for
  // none; 320 x 240, which the server's segmentation thins to the same cloud as 640 x 480
  // (and a day of frames held for streaming stays a few hundred megabytes).
  double rgbd_rate_hz = 0.0;
  static constexpr double kCameraRateHz = 2.0;  // --rgbd on: as semap-server's --rgbd-rate
  uint32_t rgbd_width = 320;
  uint32_t rgbd_height = 240;
  // The camera's mount; unset: the simulator's (0.9 m up, 20 degrees down).
  std::optional<double> camera_height_m, camera_tilt_deg;
  // The robot sends the poses of its own localiser (sim::ScenarioOptions::own_localiser),
  // which the server checks against the map instead of localising it.
  bool own_poses = false;
  // From this day on (0: the first) the robot has no laser, only its camera; -1: never.
  int camera_only_from_run = -1;
  // Small things on the house's tops (sim::ScenarioOptions::small_things), scored apart
  // in live_small.csv.
  int small_things = 0;
  // After each day's tour, the robot drives the looks SuggestLooks gives within this
  // share of the tour's length (0: it does not look again), as semap-agent --look-again.
  double look_again = 0.0;
  // After each day (and its looks), the site is refined with hindsight (Objects.Refine).
  bool refine = false;
  // After each day (and its looks and refinement), a simulated user answers at most this
  // many of the questions the service asks (Objects.ListQuestions), from the truth.
  int answers_per_day = 0;
  uint32_t reobservation_views = 20;  // a re-observation is a track of at least this many views
  double where_is_tolerance_m = 0.3;
};

inline constexpr char kThesisLiveScenario[] = "thesis-live";

// The scores per seed (name "live", with the curve of learned objects per distinct one
// after each day) and every learned observation against its truth ("live_observations").
absl::StatusOr<std::vector<ExperimentOutput>> RunLiveExperiment(
    const LiveOptions& options, const std::function<void(const std::string&)>& progress);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_LIVE_EXPERIMENT_H_
