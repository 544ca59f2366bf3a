#ifndef SEMAP_EVAL_LIVE_EXPERIMENT_H_
#define SEMAP_EVAL_LIVE_EXPERIMENT_H_

#include <cstdint>
#include <functional>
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
  uint64_t first_seed = 1;
  int seeds = 5;
  int runs = 8;
  double laser_rate_hz = 8.0;
  uint32_t reobservation_views = 20;  // a re-observation is a track of at least this many views
  double where_is_tolerance_m = 0.3;
};

// The scores per seed (name "live", with the curve of learned objects per distinct one
// after each day) and every learned observation against its truth ("live_observations").
absl::StatusOr<std::vector<ExperimentOutput>> RunLiveExperiment(
    const LiveOptions& options, const std::function<void(const std::string&)>& progress);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_LIVE_EXPERIMENT_H_
