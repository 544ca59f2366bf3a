// Every CARMEN log of ../shared/data, read with the counts SOURCES.md gives.

#include "robot-agent/replay/carmen_log.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace semap::replay {
namespace {

using ::testing::HasSubstr;

struct Expected {
  const char* file;
  std::size_t scans;
  std::size_t beams;
  std::size_t odom;
};

class CarmenLogTest : public ::testing::TestWithParam<Expected> {};

TEST_P(CarmenLogTest, ReadsEveryScanWithExplicitGeometry) {
  const Expected& e = GetParam();
  absl::StatusOr<CarmenLog> log = ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/" + e.file);
  ASSERT_TRUE(log.ok()) << log.status();
  EXPECT_EQ(log->scans.size(), e.scans);
  EXPECT_EQ(log->odom, e.odom);
  for (const LogScan& scan : log->scans) {
    ASSERT_EQ(scan.scan.ranges.size(), e.beams) << "line " << scan.line;
    for (float r : scan.scan.ranges) ASSERT_TRUE(std::isfinite(r) && r >= 0 && r <= scan.scan.range_max);
    EXPECT_GT(scan.scan.angle_increment, 0.0f);
    // Every beam fan covers about half a turn.
    EXPECT_NEAR(scan.scan.angle_increment * (e.beams - 1), std::numbers::pi, 0.03);
  }
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, CarmenLogTest,
    ::testing::Values(Expected{"intel-corrected.log.gz", 910, 180, 14541}, Expected{"aces-corrected.log.gz", 440, 180, 7814},
                      Expected{"csail-corrected.log.gz", 406, 361, 2394},
                      Expected{"freiburg-079-corrected.log.gz", 4791, 360, 9725},
                      Expected{"freiburg-101-corrected.log.gz", 292, 360, 4569},
                      Expected{"infinite-corridor-corrected.log.gz", 1941, 180, 18191},
                      Expected{"belgioioso-corrected.log.gz", 395, 361, 4442},
                      Expected{"fhw-corrected.log.gz", 488, 180, 13935},
                      Expected{"seattle-corrected.log.gz", 241, 361, 19311},
                      Expected{"edmonton-corrected.log.gz", 340, 180, 6351},
                      Expected{"acapulco-corrected.log.gz", 861, 181, 12142},
                      Expected{"orebro-corrected.log.gz", 237, 181, 255},
                      Expected{"freiburg-campus-corrected.log.gz", 2008, 360, 17691},
                      Expected{"mit-csail.clf", 1988, 361, 0}, Expected{"csail.log", 686, 361, 0},
                      Expected{"demo_stationary_simple_environment.carmen.log", 1265, 512, 0}),
    [](const ::testing::TestParamInfo<Expected>& param) {
      std::string name = param.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(CarmenLog, FlaserBeamsStartAtMinusNinetyDegrees) {
  absl::StatusOr<CarmenLog> log = ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/intel-corrected.log.gz");
  ASSERT_TRUE(log.ok());
  const LaserScan& scan = log->scans.front().scan;
  EXPECT_NEAR(scan.angle_min, -std::numbers::pi / 2, 1e-6);
  EXPECT_NEAR(scan.angle_increment, std::numbers::pi / 180, 1e-6);
  EXPECT_FLOAT_EQ(scan.range_max, 50.0f);
  // The SICK "no return" (81.91) reads as range_max, never as a return.
  std::size_t no_return = 0;
  for (const LogScan& s : log->scans) {
    for (float r : s.scan.ranges) no_return += r >= s.scan.range_max;
  }
  EXPECT_GT(no_return, 0u);
}

TEST(CarmenLog, RobotLaserCarriesTheLaserPoseOnTheRobotAndTheCorrectedPose) {
  absl::StatusOr<CarmenLog> log = ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/csail.log");
  ASSERT_TRUE(log.ok());
  const LogScan& first = log->scans.front();
  EXPECT_EQ(first.message, "ROBOTLASER1");
  EXPECT_NEAR(first.robot_pose.x, 0.0, 1e-6);  // SOURCES.md: starts at (0, 0, 0)
  EXPECT_NEAR(first.scan.angle_min, -1.570796, 1e-5);
  EXPECT_FLOAT_EQ(first.scan.range_max, 80.0f);
  EXPECT_LT(std::abs(first.scan.sensor_pose.x), 1.0);
}

TEST(CarmenLog, InfAndNanNoReturnsBecomeRangeMax) {
  absl::StatusOr<CarmenLog> log =
      ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/demo_stationary_simple_environment.carmen.log");
  ASSERT_TRUE(log.ok());
  std::size_t at_max = 0;
  for (const LogScan& s : log->scans) {
    for (float r : s.scan.ranges) at_max += r == s.scan.range_max;
  }
  // SOURCES.md: 426298 inf and 4413 nan beams.
  EXPECT_GE(at_max, 426298u + 4413u);
  EXPECT_NEAR(log->scans.front().scan.range_max, 5.6, 1e-4);
}

TEST(CarmenLog, AMalformedLineIsReportedWithFileAndLineNumber) {
  testing::TempDir dir;
  const std::string path = dir.File("broken.log");
  testing::WriteFileBytes(path,
                          "# a comment\n"
                          "ODOM 0 0 0 0 0 0 1.0 host 0.1\n"
                          "FLASER 180 1.0 2.0 3.0\n"
                          "ODOM 0 0 0 0 0 0 2.0 host 0.2\n");
  const absl::Status status = ReadCarmenLog(path).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr(path + ":3: FLASER: expected 180 ranges"));
  testing::WriteFileBytes(path, "ODOM 0 zero 0 0 0 0 1.0 host 0.1\n");
  EXPECT_THAT(std::string(ReadCarmenLog(path).status().message()), HasSubstr(":1: ODOM: the odometry pose is 'zero'"));
  EXPECT_EQ(ReadCarmenLog(dir.File("missing.log")).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace semap::replay
