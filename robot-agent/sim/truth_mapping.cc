#include "robot-agent/sim/truth_mapping.h"

namespace semap::sim {

std::vector<SimFrame> MapRunsFromTruth(ScenarioRunner& runner, int first_kept_run, StaticMap& map) {
  std::vector<SimFrame> kept;
  while (std::optional<SimFrame> f = runner.Next()) {
    if (f->truth.run < first_kept_run) {
      if (f->frame.scan) map.InsertScan(f->truth.robot_pose, *f->frame.scan);
    } else {
      kept.push_back(std::move(*f));
    }
  }
  return kept;
}

ScenarioOptions HouseDays(uint64_t seed, int runs) {
  ScenarioOptions options;
  options.kind = ScenarioKind::kDays;
  options.seed = seed;
  options.runs = runs;
  options.laser_rate_hz = 8.0;
  return options;
}

}  // namespace semap::sim
