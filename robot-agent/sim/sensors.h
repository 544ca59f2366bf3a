#ifndef SEMAP_ROBOT_AGENT_SIM_SENSORS_H_
#define SEMAP_ROBOT_AGENT_SIM_SENSORS_H_

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

#include "core/geometry/pose2.h"
#include "core/sensors/sensor_frame.h"
#include "robot-agent/sim/segment_world.h"
#include "robot-agent/sim/world.h"

namespace semap::sim {

// A laser scan of the scene. Beams hitting dark or shiny surfaces drop out (read
// range_max) with the surface's probability and are noisier; beam_ids receives, per beam,
// the id of what it hit (kNoHit, kStaticStructure or an object id), dropped or not.
LaserScan SimulateLaser(const Scene& scene, const Pose2& map_from_robot, const LaserModel& laser,
                        std::mt19937_64& rng, std::vector<int32_t>* beam_ids);

// An RGB-D camera like the Kinect: 57 x 43 degrees, 640 x 480 (or lower), depth usable
// from 0.5 to 3.5 m with noise growing as the square of the depth.
struct CameraModel {
  uint32_t width = 640;
  uint32_t height = 480;
  double horizontal_fov_deg = 57.0;
  double vertical_fov_deg = 43.0;
  double min_depth_m = 0.5;
  double max_depth_m = 3.5;
  double depth_noise_per_m2 = 0.0019;  // sigma = k z^2 (Khoshelham and Elberink 2012: ~1.9 mm/m^2)
  double colour_noise = 3.0;           // per channel, 0-255 scale
  double mount_x_m = 0.1;              // camera position on the robot
  double mount_z_m = 0.9;
  double tilt_down_deg = 20.0;         // pitch towards the floor
  CameraPose RobotFromCamera() const;
};

// An RGB-D image of the scene under `illumination` (1 = nominal; runs vary it); pixel_ids
// receives, per pixel (row-major), the id of what the pixel's ray hit, in range or not.
RgbdImage SimulateCamera(const Scene& scene, const Pose2& map_from_robot, const CameraModel& camera,
                         double illumination, std::mt19937_64& rng, std::vector<int32_t>* pixel_ids);

// Wheel odometry with drift: each motion increment is scaled by Gaussian noise, and by
// the systematic errors of a wrong wheel radius or an uneven pair of wheels.
struct OdometryModel {
  double translation_noise = 0.02;   // sigma of the relative error of a translation
  double rotation_noise = 0.02;      // sigma of the relative error of a rotation
  double rotation_per_metre = 0.01;  // sigma of heading error per metre driven, radians
  double scale_error = 0.0;          // every translation reads this much too long (0.03: 3 %)
  double heading_bias_per_metre = 0.0;  // radians of heading gained per metre driven
};

// The odometry error models the localisation experiments run: "exact"; "scale1" and
// "scale3" (1 % and 3 % too long, with as much random noise); "bias" (2 degrees of
// heading per metre, with the default noise); "default" (the OdometryModel defaults).
absl::StatusOr<OdometryModel> OdometryByName(const std::string& name);

class Odometry {
 public:
  Odometry(const OdometryModel& model, const Pose2& start, uint64_t seed)
      : model_(model), pose_(start), rng_(seed) {}
  // Advances by the true motion between two poses and returns the odometry pose.
  Pose2 Step(const Pose2& true_before, const Pose2& true_after);
  const Pose2& pose() const { return pose_; }

 private:
  OdometryModel model_;
  Pose2 pose_;
  std::mt19937_64 rng_;
};

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_SENSORS_H_
