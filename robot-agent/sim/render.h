#ifndef SEMAP_ROBOT_AGENT_SIM_RENDER_H_
#define SEMAP_ROBOT_AGENT_SIM_RENDER_H_

#include <string>

#include "absl/status/status.h"
#include "robot-agent/sim/scenario.h"

namespace semap::sim {

// Draws a scenario so a person can see it: walls, furniture, the objects of the first run
// (labelled), every run's trajectory, and `frame`'s scan from where it was taken.
absl::Status RenderScenario(const ScenarioRunner& runner, const SimFrame& frame, const std::string& png_path,
                            double pixels_per_metre = 60.0);

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_RENDER_H_
