#include "core/rgbd/coloured_cloud.h"

#include <algorithm>

#include <Eigen/Geometry>

namespace semap {

Eigen::Matrix3f CameraRotation(const CameraPose& pose) {
  return Eigen::Quaternionf(static_cast<float>(pose.qw), static_cast<float>(pose.qx), static_cast<float>(pose.qy),
                            static_cast<float>(pose.qz))
      .normalized()
      .toRotationMatrix();
}

Eigen::Vector3f CameraPosition(const CameraPose& pose) {
  return Eigen::Vector3d(pose.x, pose.y, pose.z).cast<float>();
}

ColouredCloud CloudFromImage(const RgbdImage& image, const CloudOptions& options) {
  const Eigen::Matrix3f rotation = CameraRotation(image.camera_pose);
  const Eigen::Vector3f position = CameraPosition(image.camera_pose);
  const uint32_t step = std::max<uint32_t>(1, image.width / std::max<uint32_t>(1, options.row_pixels));
  const double min_mm = 1000.0 * options.min_depth_m, max_mm = 1000.0 * options.max_depth_m;
  ColouredCloud cloud;
  cloud.reserve(static_cast<std::size_t>(image.width / step + 1) * (image.height / step + 1));
  for (uint32_t v = 0; v < image.height; v += step) {
    for (uint32_t u = 0; u < image.width; u += step) {
      const uint16_t mm = image.DepthMm(u, v);
      if (mm == 0 || mm < min_mm || mm > max_mm) continue;
      const float z = 0.001f * mm;
      const Eigen::Vector3f in_camera(static_cast<float>((u - image.cx) / image.fx) * z,
                                      static_cast<float>((v - image.cy) / image.fy) * z, z);
      const std::size_t pixel = static_cast<std::size_t>(v) * image.width + u;
      cloud.push_back({rotation * in_camera + position,
                       {image.rgb[3 * pixel], image.rgb[3 * pixel + 1], image.rgb[3 * pixel + 2]}});
    }
  }
  return cloud;
}

}  // namespace semap
