#ifndef SEMAP_CORE_RGBD_COLOURED_CLOUD_H_
#define SEMAP_CORE_RGBD_COLOURED_CLOUD_H_

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/sensors/sensor_frame.h"

namespace semap {

// A point of an RGB-D view with its colour. Plain data, so that the RGB-D code's users
// never see PCL: the conversion to PCL's types stays inside the .cc files that need it.
struct ColouredPoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  std::array<uint8_t, 3> rgb = {0, 0, 0};
};
using ColouredCloud = std::vector<ColouredPoint>;

struct CloudOptions {
  // At most this many pixels of a row, and as many rows in proportion (every k-th pixel of
  // every k-th row, k = width / row_pixels): the voxel filter that follows keeps one point
  // per centimetre, and 160 across a Kinect's 57 degrees are 1.3 cm apart at 2 m.
  uint32_t row_pixels = 160;
  double min_depth_m = 0.4;  // nearer than the Kinect measures: noise
  double max_depth_m = 4.0;  // the thesis's segmentation range: farther, depth steps pass 5 cm
};

// The image's pixels with a depth in range, back-projected through its intrinsics and
// moved into the robot frame by its camera pose (robot_from_camera).
ColouredCloud CloudFromImage(const RgbdImage& image, const CloudOptions& options);

// The camera's position and rotation in the robot frame, as a rigid transform.
Eigen::Matrix3f CameraRotation(const CameraPose& pose);
Eigen::Vector3f CameraPosition(const CameraPose& pose);

}  // namespace semap

#endif  // SEMAP_CORE_RGBD_COLOURED_CLOUD_H_
