#include "bench/ingest/recorded_fleet.h"

#include <optional>

#include "robot-agent/frame_to_proto.h"
#include "robot-agent/sim/scenario.h"

namespace semap::bench {

absl::StatusOr<RecordedFleet> RecordFleet(const FleetOptions& options) {
  sim::ScenarioOptions scenario;
  scenario.world = options.world;
  scenario.kind = sim::ScenarioKind::kDays;
  scenario.runs = 2;
  scenario.seed = options.seed;
  scenario.laser_rate_hz = options.laser_rate_hz;
  absl::StatusOr<sim::OdometryModel> exact = sim::OdometryByName("exact");
  if (!exact.ok()) return exact.status();
  scenario.odometry = *exact;
  absl::StatusOr<std::unique_ptr<sim::ScenarioRunner>> runner = sim::ScenarioRunner::Create(scenario);
  if (!runner.ok()) return runner.status();
  RecordedFleet fleet;
  while (std::optional<sim::SimFrame> f = (*runner)->Next()) {
    (f->truth.run == 0 ? fleet.mapping_day : fleet.touring_day).push_back(agent::ToProto(f->frame));
  }
  if (fleet.mapping_day.empty() || fleet.touring_day.empty()) {
    return absl::InternalError("the scenario made no frames for one of its two days");
  }
  return fleet;
}

}  // namespace semap::bench
