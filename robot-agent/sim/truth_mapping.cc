#include "robot-agent/sim/truth_mapping.h"

namespace semap::sim {

std::vector<SimFrame> MapRunsFromTruth(ScenarioRunner& runner, int first_kept_run, StaticMap& map) {
  std::vector<SimFrame> kept;
  while (std::optional<SimFrame> f = runner.Next()) {
    if (f->truth.run < first_kept_run) {
      map.InsertScan(f->truth.robot_pose, f->frame.scan);
    } else {
      kept.push_back(std::move(*f));
    }
  }
  return kept;
}

}  // namespace semap::sim
