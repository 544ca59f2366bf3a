#include "robot-agent/sim/room_scenario.h"

#include <cmath>
#include <numbers>
#include <random>

#include "robot-agent/sim/sensors.h"
#include "robot-agent/sim/world.h"

namespace semap::sim {

SegmentWorld MakeRoom(const RoomScenario& scenario) {
  SegmentWorld world;
  world.AddRectangle({0.0, 0.0}, {scenario.width_m, scenario.height_m});
  return world;
}

std::vector<Pose2> RoomTrajectory(const RoomScenario& scenario) {
  std::vector<Pose2> poses;
  const double cx = scenario.width_m / 2, cy = scenario.height_m / 2;
  const double rx = std::max(0.1, cx - 1.0), ry = std::max(0.1, cy - 1.0);
  for (int i = 0; i < scenario.frames; ++i) {
    const double phase = 2.0 * std::numbers::pi * i / std::max(1, scenario.frames);
    // Heading along the loop, so the 270 degree scanner sees every wall over the run.
    poses.push_back({cx + rx * std::cos(phase), cy + ry * std::sin(phase),
                     NormaliseAngle(phase + std::numbers::pi / 2)});
  }
  return poses;
}

std::vector<SensorFrame> RoomFrames(const RoomScenario& scenario, const std::string& site_id,
                                    const std::string& session_id) {
  World world;
  world.walls = MakeRoom(scenario);
  const Scene scene(world, 0.0);
  std::mt19937_64 rng(scenario.seed);
  std::vector<SensorFrame> frames;
  const std::vector<Pose2> poses = RoomTrajectory(scenario);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SensorFrame frame;
    frame.site_id = site_id;
    frame.robot_id = "sim-room";
    frame.session_id = session_id;
    frame.sequence = i + 1;
    frame.timestamp = static_cast<double>(i) / scenario.rate_hz;
    frame.odometry = poses[i];
    frame.scan = SimulateLaser(scene, poses[i], scenario.laser, rng, nullptr);
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace semap::sim
