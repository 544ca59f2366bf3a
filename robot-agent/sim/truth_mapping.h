#ifndef SEMAP_ROBOT_AGENT_SIM_TRUTH_MAPPING_H_
#define SEMAP_ROBOT_AGENT_SIM_TRUTH_MAPPING_H_

#include <vector>

#include "core/mapping/static_map.h"
#include "robot-agent/sim/scenario.h"

namespace semap::sim {

// Experiments on one part of the method at a time need the others out of the way: this
// folds the frames of the runs before `first_kept_run` into `map` at their true poses (a
// perfectly localised robot), and returns the frames of the later runs.
std::vector<SimFrame> MapRunsFromTruth(ScenarioRunner& runner, int first_kept_run, StaticMap& map);

// Days in the house (objects moved between runs) at 8 scans a second, which keeps the
// tests and benchmarks that use them quick; `runs` 0 is the scenario's default.
ScenarioOptions HouseDays(uint64_t seed, int runs = 0);

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_TRUTH_MAPPING_H_
