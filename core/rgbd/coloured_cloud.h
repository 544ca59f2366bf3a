#ifndef SEMAP_CORE_RGBD_COLOURED_CLOUD_H_
#define SEMAP_CORE_RGBD_COLOURED_CLOUD_H_

#include <array>
#include <cmath>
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

// Two horizontal axes for a frame whose upward direction is `up`: points' places on the
// floor.
class FloorAxes {
 public:
  explicit FloorAxes(const Eigen::Vector3f& up) {
    const Eigen::Vector3f any = std::abs(up.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
    a_ = up.cross(any).normalized();
    b_ = up.cross(a_);
  }
  Eigen::Vector2f On(const Eigen::Vector3f& p) const { return {a_.dot(p), b_.dot(p)}; }
  // The 3D direction of a direction on the floor.
  Eigen::Vector3f Direction(const Eigen::Vector2f& d) const { return d.x() * a_ + d.y() * b_; }

 private:
  Eigen::Vector3f a_, b_;
};

// The camera's position and rotation in the robot frame, as a rigid transform.
Eigen::Matrix3f CameraRotation(const CameraPose& pose);
Eigen::Vector3f CameraPosition(const CameraPose& pose);

}  // namespace semap

#endif  // SEMAP_CORE_RGBD_COLOURED_CLOUD_H_
