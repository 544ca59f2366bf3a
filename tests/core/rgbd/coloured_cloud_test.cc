// Depth images to points in the robot frame, against geometry known in closed form.

#include "core/rgbd/coloured_cloud.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace semap {
namespace {

// A 4 x 4 image of a wall 2 m ahead of a camera 0.9 m up on the robot, looking along the
// robot's x (camera axes: z forward, x right, y down).
RgbdImage WallAhead(uint16_t depth_mm) {
  RgbdImage image;
  image.width = image.height = 4;
  image.fx = image.fy = 2.0;
  image.cx = image.cy = 1.5;
  image.depth_le16.assign(2 * 16, 0);
  image.rgb.assign(3 * 16, 0);
  for (std::size_t i = 0; i < 16; ++i) {
    image.SetDepthMm(i, depth_mm);
    image.rgb[3 * i] = 200;  // red
  }
  Eigen::Matrix3d axes;
  axes.col(0) = Eigen::Vector3d(0, -1, 0);
  axes.col(1) = Eigen::Vector3d(0, 0, -1);
  axes.col(2) = Eigen::Vector3d(1, 0, 0);
  const Eigen::Quaterniond q(axes);
  image.camera_pose = {0.1, 0.0, 0.9, q.w(), q.x(), q.y(), q.z()};
  return image;
}

TEST(ColouredCloud, PixelsBackProjectIntoTheRobotFrame) {
  CloudOptions options;
  options.row_pixels = 4;  // every pixel
  const ColouredCloud cloud = CloudFromImage(WallAhead(2000), options);
  ASSERT_EQ(cloud.size(), 16u);
  for (const ColouredPoint& p : cloud) {
    EXPECT_NEAR(p.position.x(), 2.1, 1e-5);  // 2 m ahead of the camera, 0.1 m ahead of the robot
    EXPECT_LE(std::abs(p.position.y()), 1.5f * 2.0f / 2.0f + 1e-5f);
    EXPECT_EQ(p.rgb[0], 200);
  }
  // Pixel (0, 0) is up and to the left: +y (left) and +z (up) in the robot frame.
  EXPECT_NEAR(cloud[0].position.y(), 1.5, 1e-5);
  EXPECT_NEAR(cloud[0].position.z(), 0.9 + 1.5, 1e-5);
}

TEST(ColouredCloud, DepthsOutOfRangeAndMissingAreLeftOut) {
  EXPECT_TRUE(CloudFromImage(WallAhead(0), CloudOptions{}).empty());     // no depth
  EXPECT_TRUE(CloudFromImage(WallAhead(5000), CloudOptions{}).empty());  // beyond 4 m
  EXPECT_TRUE(CloudFromImage(WallAhead(300), CloudOptions{}).empty());   // nearer than 0.4 m
}

}  // namespace
}  // namespace semap
