#ifndef SEMAP_CORE_SENSORS_SENSOR_FRAME_H_
#define SEMAP_CORE_SENSORS_SENSOR_FRAME_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/pose2.h"

namespace semap {

// A planar laser scan (ROS sensor_msgs/LaserScan convention). Ranges at or above range_max
// mean "no return"; ranges below range_min are invalid readings.
struct LaserScan {
  float angle_min = 0.0f;        // radians, sensor frame
  float angle_increment = 0.0f;  // radians between beams
  float range_min = 0.0f;        // metres
  float range_max = 0.0f;        // metres
  std::vector<float> ranges;     // metres, one per beam
  std::vector<float> intensities;  // empty, or one per beam
  Pose2 sensor_pose;               // robot_from_sensor

  double BeamAngle(std::size_t i) const {
    return static_cast<double>(angle_min) + static_cast<double>(angle_increment) * i;
  }
  bool IsReturn(float range) const { return range >= range_min && range < range_max; }
};

// Camera pose on the robot: translation and unit quaternion (w, x, y, z).
struct CameraPose {
  double x = 0, y = 0, z = 0;
  double qw = 1, qx = 0, qy = 0, qz = 0;
};

// A registered depth + colour image.
struct RgbdImage {
  uint32_t width = 0;
  uint32_t height = 0;
  // Kept as received (little-endian uint16 millimetres, width * height of them, row-major,
  // 0 = no depth) so that a size that disagrees with width * height is reported, not cut.
  std::vector<uint8_t> depth_le16;
  std::vector<uint8_t> rgb;  // width * height * 3, packed R, G, B

  uint16_t DepthMm(uint32_t u, uint32_t v) const {
    const std::size_t i = 2 * (static_cast<std::size_t>(v) * width + u);
    return static_cast<uint16_t>(depth_le16[i] | (depth_le16[i + 1] << 8));
  }
  // Writes pixel `pixel`'s (v * width + u) depth, as DepthMm reads it.
  void SetDepthMm(std::size_t pixel, uint16_t mm) {
    depth_le16[2 * pixel] = static_cast<uint8_t>(mm & 0xff);
    depth_le16[2 * pixel + 1] = static_cast<uint8_t>(mm >> 8);
  }
  double fx = 0, fy = 0, cx = 0, cy = 0;
  CameraPose camera_pose;          // robot_from_camera
};

// A pose the robot already has in the site's map frame (from its own localiser: AMCL,
// slam_toolbox), with its uncertainty as standard deviations.
struct RobotMapPose {
  Pose2 map_from_robot;
  double sigma_xy_m = 0.0;
  double sigma_theta_rad = 0.0;
};

// One synchronised reading of a robot's sensors, as it arrives from the robot. A frame
// without a laser scan carries a camera image or its pose in the map frame (a robot with
// only a depth camera).
struct SensorFrame {
  std::string site_id;
  std::string robot_id;
  std::string session_id;
  uint64_t sequence = 0;
  double timestamp = 0.0;  // seconds
  Pose2 odometry;          // odom_from_robot
  std::optional<LaserScan> scan;
  std::optional<RgbdImage> rgbd;
  std::optional<RobotMapPose> map_pose;
};

}  // namespace semap

#endif  // SEMAP_CORE_SENSORS_SENSOR_FRAME_H_
