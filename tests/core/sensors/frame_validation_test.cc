#include "core/sensors/frame_validation.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace semap {
namespace {

using ::testing::HasSubstr;

SensorFrame ValidFrame() {
  SensorFrame frame;
  frame.site_id = "lab";
  frame.session_id = "run-1";
  frame.robot_id = "r1";
  frame.sequence = 1;
  frame.timestamp = 100.0;
  frame.scan.emplace();
  frame.scan->angle_min = -1.0f;
  frame.scan->angle_increment = 0.01f;
  frame.scan->range_min = 0.1f;
  frame.scan->range_max = 30.0f;
  frame.scan->ranges.assign(201, 2.0f);
  return frame;
}

RgbdImage ValidImage(uint32_t w, uint32_t h) {
  RgbdImage image;
  image.width = w;
  image.height = h;
  image.depth_le16.assign(2u * w * h, 0);
  image.rgb.assign(3u * w * h, 0);
  image.fx = image.fy = 525.0;
  image.cx = w / 2.0;
  image.cy = h / 2.0;
  return image;
}

void ExpectInvalid(const SensorFrame& frame, const std::string& field_and_rule) {
  const absl::Status status = ValidateFrame(frame);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr(field_and_rule));
}

TEST(FrameValidation, AcceptsAWellFormedFrame) {
  EXPECT_TRUE(ValidateFrame(ValidFrame()).ok());
  SensorFrame with_camera = ValidFrame();
  with_camera.rgbd = ValidImage(64, 48);
  EXPECT_TRUE(ValidateFrame(with_camera).ok());
}

TEST(FrameValidation, RejectsAScanWithoutRanges) {
  SensorFrame frame = ValidFrame();
  frame.scan->ranges.clear();
  ExpectInvalid(frame, "scan.ranges has 0 values");
}

TEST(FrameValidation, NamesTheBeamHoldingANonFiniteOrNegativeRange) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), -0.5f}) {
    SensorFrame frame = ValidFrame();
    frame.scan->ranges[12] = bad;
    ExpectInvalid(frame, "scan.ranges[12] is ");
  }
}

TEST(FrameValidation, RejectsAZeroOrTooWideAngleIncrement) {
  SensorFrame frame = ValidFrame();
  frame.scan->angle_increment = 0.0f;
  ExpectInvalid(frame, "scan.angle_increment is 0");
  frame.scan->angle_increment = 0.1f;  // 200 steps of 0.1 rad: over three turns
  ExpectInvalid(frame, "at most one turn");
}

TEST(FrameValidation, RejectsInconsistentRangeLimits) {
  SensorFrame frame = ValidFrame();
  frame.scan->range_max = 0.05f;
  ExpectInvalid(frame, "scan.range_max is 0.05; it must be above range_min");
  frame = ValidFrame();
  frame.scan->range_max = 1e5f;
  ExpectInvalid(frame, "at most 1000");
  frame = ValidFrame();
  frame.scan->range_min = -1.0f;
  ExpectInvalid(frame, "scan.range_min is -1");
}

TEST(FrameValidation, RejectsAbsurdSizes) {
  SensorFrame frame = ValidFrame();
  frame.scan->angle_increment = 1e-5f;
  frame.scan->ranges.assign(100001, 1.0f);
  ExpectInvalid(frame, "scan.ranges has 100001 values; a scan needs 1 to 100000");
  frame = ValidFrame();
  frame.rgbd = ValidImage(2, 2);
  frame.rgbd->width = 100000;
  ExpectInvalid(frame, "rgbd.width is 100000");
}

TEST(FrameValidation, RejectsSizesThatDisagree) {
  SensorFrame frame = ValidFrame();
  frame.scan->intensities.assign(7, 1.0f);
  ExpectInvalid(frame, "scan.intensities has 7 values");
  frame = ValidFrame();
  frame.rgbd = ValidImage(64, 48);
  frame.rgbd->depth_le16.resize(100);
  ExpectInvalid(frame, "rgbd.depth has 100 bytes; width x height (64 x 48) needs 6144");
  frame.rgbd = ValidImage(64, 48);
  frame.rgbd->rgb.resize(5);
  ExpectInvalid(frame, "rgbd.color has 5 bytes");
}

TEST(FrameValidation, RejectsBadCameraGeometry) {
  SensorFrame frame = ValidFrame();
  frame.rgbd = ValidImage(4, 4);
  frame.rgbd->fx = 0.0;
  ExpectInvalid(frame, "rgbd.fx is 0");
  frame.rgbd = ValidImage(4, 4);
  frame.rgbd->camera_pose.qw = 2.0;
  ExpectInvalid(frame, "unit quaternion");
}

TEST(FrameValidation, RejectsMissingIdsAndSequenceZero) {
  SensorFrame frame = ValidFrame();
  frame.session_id.clear();
  ExpectInvalid(frame, "session_id is empty");
  frame = ValidFrame();
  frame.sequence = 0;
  ExpectInvalid(frame, "sequence is 0");
  frame = ValidFrame();
  frame.site_id = "lab/../etc";
  ExpectInvalid(frame, "site_id contains '/'");
  frame.site_id = "";
  ExpectInvalid(frame, "site_id has 0 characters");
}

TEST(FrameValidation, RejectsNonFiniteOrFarAwayPoses) {
  SensorFrame frame = ValidFrame();
  frame.odometry.theta = std::nan("");
  ExpectInvalid(frame, "odometry.theta is nan");
  frame = ValidFrame();
  frame.odometry.x = 5e6;
  ExpectInvalid(frame, "odometry.x is 5e+06");
  frame = ValidFrame();
  frame.timestamp = std::numeric_limits<double>::infinity();
  ExpectInvalid(frame, "timestamp is inf");
}

// A robot with only a depth camera sends no scan; a frame with neither a scan, a camera
// image nor a pose of its own says nothing.
TEST(FrameValidation, AFrameWithoutAScanNeedsACameraImageOrAPose) {
  SensorFrame frame = ValidFrame();
  frame.scan.reset();
  ExpectInvalid(frame, "scan is missing; a frame without a laser scan needs rgbd or map_pose");
  SensorFrame camera_only = frame;
  camera_only.rgbd = ValidImage(4, 3);
  camera_only.rgbd->camera_pose = {0, 0, 1, 1, 0, 0, 0};
  EXPECT_TRUE(ValidateFrame(camera_only).ok());
  SensorFrame placed = frame;
  placed.map_pose = RobotMapPose{{1.0, 2.0, 0.5}, 0.05, 0.02};
  EXPECT_TRUE(ValidateFrame(placed).ok());
}

TEST(FrameValidation, ARobotsOwnPoseMustBeFiniteWithSigmasOfZeroOrMore) {
  SensorFrame frame = ValidFrame();
  frame.map_pose = RobotMapPose{{1.0, 2.0, 0.5}, 0.0, 0.0};
  EXPECT_TRUE(ValidateFrame(frame).ok());  // 0: the robot does not say
  frame.map_pose->map_from_robot.y = std::nan("");
  ExpectInvalid(frame, "map_pose.pose.y is nan");
  frame.map_pose->map_from_robot.y = -2e6;
  ExpectInvalid(frame, "map_pose.pose.y is -2e+06; its magnitude must be at most");
  frame.map_pose->map_from_robot.y = 2.0;
  frame.map_pose->sigma_xy_m = -0.1;
  ExpectInvalid(frame, "map_pose.sigma_xy is -0.1; a standard deviation must be >= 0");
  frame.map_pose->sigma_xy_m = 0.1;
  frame.map_pose->sigma_theta_rad = std::numeric_limits<double>::infinity();
  ExpectInvalid(frame, "map_pose.sigma_theta is inf");
}

}  // namespace
}  // namespace semap
