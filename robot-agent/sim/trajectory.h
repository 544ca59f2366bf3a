#ifndef SEMAP_ROBOT_AGENT_SIM_TRAJECTORY_H_
#define SEMAP_ROBOT_AGENT_SIM_TRAJECTORY_H_

#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"

namespace semap::sim {

// The robot's true pose at one instant.
struct TimedPose {
  double time = 0.0;  // seconds from the start of the run
  Pose2 pose;
};

struct MotionLimits {
  double speed_mps = 0.3;       // a cautious indoor robot
  double turn_rate_rps = 0.6;   // turning in place
  double rate_hz = 40.0;        // one pose per laser scan (UTM-30LX: 40 Hz)
};

// Drives from `start` through the waypoints: turns in place to face the next one, then
// goes straight to it.
std::vector<TimedPose> FollowWaypoints(const Pose2& start, const std::vector<Eigen::Vector2d>& waypoints,
                                       const MotionLimits& limits);

// A spiral around `centre` from radius r_start to r_end over `turns`, heading along the
// path (the object stays at the robot's side, inside the laser's 270 degrees): thesis 4.4.
std::vector<TimedPose> Spiral(const Eigen::Vector2d& centre, double r_start, double r_end, double turns,
                              double start_angle, bool counter_clockwise, const MotionLimits& limits);

// Approach from `bearing` (radians, seen from the object): start `start_distance` away
// facing the object, drive to `circle_radius`, then go round it along an arc of `arc`
// radians (thesis 5.4.1: "going toward an object from a different angle and then getting
// around it").
std::vector<TimedPose> ApproachAndCircle(const Eigen::Vector2d& centre, double bearing, double start_distance,
                                         double circle_radius, double arc, const MotionLimits& limits);

// Where a walker going back and forth along the path at `speed` is at time t.
Pose2 WalkerPose(const std::vector<Eigen::Vector2d>& path, double speed, double t);

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_TRAJECTORY_H_
