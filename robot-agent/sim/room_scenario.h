#ifndef SEMAP_ROBOT_AGENT_SIM_ROOM_SCENARIO_H_
#define SEMAP_ROBOT_AGENT_SIM_ROOM_SCENARIO_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/sensors/sensor_frame.h"
#include "robot-agent/sim/segment_world.h"

namespace semap::sim {

// A single empty rectangular room, walls from (0, 0) to (width, height): the smallest
// world with a known map, for the first end-to-end slice and its tests.
struct RoomScenario {
  double width_m = 6.0;
  double height_m = 4.0;
  int frames = 12;       // poses along a loop inside the room
  uint64_t seed = 1;
  double rate_hz = 40.0;  // frame timestamps are 1 / rate apart
  LaserModel laser;
};

SegmentWorld MakeRoom(const RoomScenario& scenario);

// The robot's true poses: an ellipse around the room's centre, 1 m inside the walls.
std::vector<Pose2> RoomTrajectory(const RoomScenario& scenario);

// Frames of one session walking the trajectory, with sequence numbers from 1 and exact
// odometry (the room scenario has no drift: the map frame is the odometry frame).
std::vector<SensorFrame> RoomFrames(const RoomScenario& scenario, const std::string& site_id,
                                    const std::string& session_id);

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_ROOM_SCENARIO_H_
