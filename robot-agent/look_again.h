#ifndef SEMAP_ROBOT_AGENT_LOOK_AGAIN_H_
#define SEMAP_ROBOT_AGENT_LOOK_AGAIN_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "client/objects_client.h"
#include "core/geometry/pose2.h"
#include "robot-agent/sim/scenario.h"
#include "semap/v1/objects.pb.h"

namespace semap::agent {

// What a robot drives after its tour to look again: the routes SuggestLooks gave, in
// their order, as many as fit in its budget of metres (they are chained, so it stops at
// the first that does not fit).
struct LookPlan {
  std::vector<Eigen::Vector2d> points;  // map frame, to drive through in order
  std::vector<uint64_t> objects;        // the objects looked at
  double metres = 0.0;                  // the routes' length
};

LookPlan FitLooks(const v1::SuggestLooksResponse& suggested, double budget_m);

// How many looks a robot asks for at once: more than a day's budget drives (the house's
// half-tour budget fitted 5 to 12).
inline constexpr uint32_t kLooksAsked = 20;

// Asks the server for looks from `from` (map frame) and fits them in the budget.
absl::StatusOr<LookPlan> PlanLooks(client::ObjectsClient& objects, const std::string& site, const Pose2& from,
                                   double budget_m);

// The simulated robot after run `run`'s tour: asks for looks from where the tour ended,
// fits them in `share` times the tour's length, and starts driving them
// (ScenarioRunner::StartLooks; frames from NextLook). `frames` is 0 when none fits.
struct SimulatedLooks {
  LookPlan plan;
  double budget_m = 0.0;
  std::size_t frames = 0;
};
absl::StatusOr<SimulatedLooks> StartSimulatedLooks(client::ObjectsClient& objects, sim::ScenarioRunner& runner,
                                                   std::size_t run, double share);

}  // namespace semap::agent

#endif  // SEMAP_ROBOT_AGENT_LOOK_AGAIN_H_
