// Scan-to-map matching (ScanMatcher) on a mapped room and a corridor.

#include "core/localisation/scan_matcher.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/mapping/static_map.h"
#include "core/sensors/scan_points.h"
#include "robot-agent/sim/room_scenario.h"
#include "robot-agent/sim/segment_world.h"
#include "robot-agent/sim/world.h"
#include "robot-agent/sim/sensors.h"

namespace semap {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// A world mapped from exact poses, and one scan in it with a 180 degree laser.
struct Mapped {
  explicit Mapped(const sim::SegmentWorld& walls, const Pose2& at) {
    sim::World world;
    world.walls = walls;
    const sim::Scene scene(world, 0.0);
    std::mt19937_64 rng(3);
    const sim::LaserModel laser = sim::SickLmsLaser();
    for (double dx : {-1.0, 0.0, 1.0}) {
      const Pose2 pose{at.x + dx, at.y, at.theta};
      map.InsertScan(pose, sim::SimulateLaser(scene, pose, laser, rng, nullptr));
    }
    field.Update(map.grid());
    points = ScanEndpoints(sim::SimulateLaser(scene, at, laser, rng, nullptr), Pose2{});
  }
  StaticMap map{StaticMap::Options{}};
  DistanceField field{DistanceField::Options{}};
  std::vector<Eigen::Vector2d> points;  // robot frame
};

TEST(ScanMatcher, BringsAnOffPredictionBackOntoTheWalls) {
  sim::SegmentWorld room;
  room.AddRectangle({0.0, 0.0}, {8.0, 5.0});
  const Pose2 truth{3.0, 2.0, 30 * kDegree};
  const Mapped mapped(room, truth);
  const ScanMatcher matcher(ScanMatcher::Options{});
  const Eigen::Matrix3d weak_prior = Eigen::Matrix3d::Identity();
  for (const Pose2& off : {Pose2{0.10, -0.08, 3 * kDegree}, Pose2{-0.15, 0.05, -4 * kDegree}}) {
    const Pose2 predicted{truth.x + off.x, truth.y + off.y, truth.theta + off.theta};
    const ScanMatcher::Result result = matcher.Match(mapped.points, predicted, weak_prior, mapped.field);
    // Within a cell of the truth: the map's walls are quantised to 5 cm cells.
    EXPECT_LT((result.robot_in_map.translation() - truth.translation()).norm(), 0.03);
    EXPECT_LT(std::abs(NormaliseAngle(result.robot_in_map.theta - truth.theta)), 0.3 * kDegree);
    EXPECT_GT(result.inliers, 300);
  }
}

TEST(ScanMatcher, KeepsThePredictionAlongWhatTheWallsDoNotConstrain) {
  // Two parallel walls 40 m long: looking across, only y and the heading are seen.
  sim::SegmentWorld corridor;
  corridor.AddSegment({-20.0, 0.0}, {20.0, 0.0});
  corridor.AddSegment({-20.0, 2.0}, {20.0, 2.0});
  const Pose2 truth{0.0, 1.0, 90 * kDegree};
  const Mapped mapped(corridor, truth);
  const ScanMatcher matcher(ScanMatcher::Options{});
  const double sigma_m = 0.05, sigma_rad = 0.02;
  const Eigen::Matrix3d prior =
      Eigen::Vector3d(1 / (sigma_m * sigma_m), 1 / (sigma_m * sigma_m), 1 / (sigma_rad * sigma_rad)).asDiagonal();
  const Pose2 predicted{0.3, 1.1, truth.theta};
  const ScanMatcher::Result result = matcher.Match(mapped.points, predicted, prior, mapped.field);
  EXPECT_NEAR(result.robot_in_map.y, truth.y, 0.02) << "across the corridor the walls correct it";
  EXPECT_NEAR(result.robot_in_map.x, predicted.x, 0.05) << "along it the prediction stands";
}

}  // namespace
}  // namespace semap
