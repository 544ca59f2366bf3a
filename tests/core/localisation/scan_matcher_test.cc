// Scan-to-map matching (ScanMatcher) on a mapped room, a corridor, and a room where a
// thing stands in the place of another.

#include "core/localisation/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "core/localisation/localiser.h"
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

// The map holds a box beside the robot; the box has gone and a bigger thing (an armchair,
// 0.8 by 0.8 m where the box was 0.4 by 0.6) stands in its place, its faces 0.1 to 0.2 m
// nearer the robot than the box's. Tracked frame after frame with exact odometry (each
// prediction the last match), the robot must stay on the walls, not be drawn onto the
// box's outline: a pull that does not fall with distance (Huber weights) moves it a few
// millimetres each frame until the walls balance it, 0.1 m or more off.
TEST(ScanMatcher, AThingInTheMapsPlaceOfAnotherDoesNotDrawTheRobotOntoIt) {
  const Eigen::Vector2d box_centre{6.8, 2.5};
  sim::SegmentWorld mapped_room;
  mapped_room.AddRectangle({0.0, 0.0}, {8.0, 5.0});
  mapped_room.AddRectangle(box_centre - Eigen::Vector2d{0.2, 0.3}, box_centre + Eigen::Vector2d{0.2, 0.3});
  const Pose2 truth{4.8, 2.5, 0.0};
  const Mapped mapped(mapped_room, truth);
  sim::World now;
  now.walls.AddRectangle({0.0, 0.0}, {8.0, 5.0});
  now.walls.AddRectangle(box_centre - Eigen::Vector2d{0.4, 0.4}, box_centre + Eigen::Vector2d{0.4, 0.4});
  const sim::Scene scene(now, 0.0);
  const ScanMatcher matcher(ScanMatcher::Options{});
  // The tracking prior of a robot creeping 6 cm a frame (Localiser's defaults).
  const double sigma_m = 0.011, sigma_rad = 0.006;
  const Eigen::Matrix3d prior =
      Eigen::Vector3d(1 / (sigma_m * sigma_m), 1 / (sigma_m * sigma_m), 1 / (sigma_rad * sigma_rad)).asDiagonal();
  double sum_m = 0.0, worst_m = 0.0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    std::mt19937_64 rng(seed);
    Pose2 placed = truth;
    for (int frame = 0; frame < 200; ++frame) {
      // Thinned as the localiser thins them.
      const std::vector<Eigen::Vector2d> points = VoxelThinned(
          ScanEndpoints(sim::SimulateLaser(scene, truth, sim::SickLmsLaser(), rng, nullptr), Pose2{}),
          Localiser::Options{}.matched_voxel_m);
      placed = matcher.Match(points, placed, prior, mapped.field).robot_in_map;
    }
    const double error_m = (placed.translation() - truth.translation()).norm();
    sum_m += error_m;
    worst_m = std::max(worst_m, error_m);
    EXPECT_LT(std::abs(NormaliseAngle(placed.theta - truth.theta)), 1.0 * kDegree) << "seed " << seed;
  }
  std::cout << "after 200 frames, 5 seeds: mean " << sum_m / 5 << " m off, worst " << worst_m << " m\n";
  // Huber weights: a mean of 0.040 m, worst 0.042 m; these weights 0.027 m, worst 0.028 m
  // (what is left: the map's 5 cm cells, the laser's noise, the thing's nearest faces).
  EXPECT_LT(sum_m / 5, 0.033);
}

}  // namespace
}  // namespace semap
