// The simulated sensors against geometry known in closed form.

#include "robot-agent/sim/sensors.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "robot-agent/sim/shape.h"
#include "robot-agent/sim/trajectory.h"

namespace semap::sim {
namespace {

World EmptyLab() {
  absl::StatusOr<World> lab = LoadWorld("lab");
  EXPECT_TRUE(lab.ok()) << lab.status();
  lab->furniture.clear();  // just the 8 x 8 m walls
  return *lab;
}

// Distance from p along direction a to the walls of the square [0, 8]^2, whose 0.1 m
// slabs put the inner faces at 0.05 and 7.95.
double ToSquareWall(const Eigen::Vector2d& p, double a) {
  const double c = std::cos(a), s = std::sin(a), lo = 0.05, hi = 7.95;
  double t = 1e9;
  if (c > 1e-12) t = std::min(t, (hi - p.x()) / c);
  if (c < -1e-12) t = std::min(t, (lo - p.x()) / c);
  if (s > 1e-12) t = std::min(t, (hi - p.y()) / s);
  if (s < -1e-12) t = std::min(t, (lo - p.y()) / s);
  return t;
}

std::vector<Eigen::Vector2d> Endpoints(const LaserScan& scan, const Pose2& robot, const std::vector<int32_t>& ids,
                                       int32_t id) {
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (ids[i] != id || !scan.IsReturn(scan.ranges[i])) continue;
    const double a = robot.theta + scan.BeamAngle(i);
    points.push_back(robot.translation() + scan.ranges[i] * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return points;
}

double Diameter(const std::vector<Eigen::Vector2d>& points) {
  double best = 0;
  for (const auto& a : points) {
    for (const auto& b : points) best = std::max(best, (a - b).norm());
  }
  return best;
}

TEST(SimulatedLaser, BeamsTowardsWallsReturnTheirDistanceWithinTheNoise) {
  const World lab = EmptyLab();
  const Scene scene(lab, 0.0);
  const Pose2 robot{3.0, 4.5, 0.4};
  std::mt19937_64 rng(3);
  std::vector<int32_t> ids;
  const LaserModel laser;  // Hokuyo UTM-30LX, sigma 1 cm
  const LaserScan scan = SimulateLaser(scene, robot, laser, rng, &ids);
  ASSERT_EQ(scan.ranges.size(), 1081u);
  double sum = 0, sum_sq = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double error = scan.ranges[i] - ToSquareWall(robot.translation(), robot.theta + scan.BeamAngle(i));
    sum += error;
    sum_sq += error * error;
    EXPECT_LT(std::abs(error), 0.05) << "beam " << i;
    EXPECT_EQ(ids[i], kStaticStructure);
  }
  const double mean = sum / 1081, sigma = std::sqrt(sum_sq / 1081 - mean * mean);
  EXPECT_LT(std::abs(mean), 0.002);
  EXPECT_NEAR(sigma, 0.01, 0.002);
}

TEST(SimulatedLaser, AnObjectsMeasuredDiameterMatchesItsShape) {
  World lab = EmptyLab();
  lab.AddObject(*FindType("bin_round"), {4.0, 4.0, 0.0});                // radius 0.15 m
  lab.AddObject(*FindType("box_large"), {4.0, 6.0, 0.0});                // 0.60 x 0.40 m
  const Scene scene(lab, 0.0);
  LaserModel laser;
  laser.noise_sigma_m = 0.0;
  std::mt19937_64 rng(1);
  std::vector<int32_t> ids;
  const Pose2 robot{2.5, 4.0, 0.0};
  const LaserScan scan = SimulateLaser(scene, robot, laser, rng, &ids);
  // A disc of radius r seen from distance d shows a chord of 2 r sqrt(1 - (r / d)^2). The
  // beams sample it every 0.25 degrees, and near the silhouette a beam step moves the hit
  // far along the grazed surface, so the extreme returns fall a little inside the chord.
  const double d = 1.5, r = 0.15, chord = 2 * r * std::sqrt(1 - (r / d) * (r / d));
  const double measured = Diameter(Endpoints(scan, robot, ids, 1));
  EXPECT_LE(measured, chord);
  EXPECT_GT(measured, chord - 0.025);
  // The box's long side faces a robot below it.
  const Pose2 below{4.0, 4.6, std::numbers::pi / 2};
  const LaserScan box_scan = SimulateLaser(scene, below, laser, rng, &ids);
  EXPECT_NEAR(Diameter(Endpoints(box_scan, below, ids, 2)), 0.60, 0.01);
}

TEST(SimulatedLaser, DarkAndShinySurfacesDropReturnsAsConfigured) {
  for (const auto& [type, expected] : std::vector<std::pair<std::string, double>>{
           {"armchair_red", 0.0}, {"armchair_black", 0.45}, {"fan_metal", 0.35}}) {
    World lab = EmptyLab();
    lab.AddObject(*FindType(type), {4.0, 4.0, 0.0});
    const Scene scene(lab, 0.0);
    std::mt19937_64 rng(11);
    int on_object = 0, dropped = 0;
    for (int k = 0; k < 144; ++k) {  // around the object, 1 to 1.6 m away
      const double a = 2 * std::numbers::pi * k / 144, d = 1.0 + 0.2 * (k % 4);
      const Pose2 robot{4.0 + d * std::cos(a), 4.0 + d * std::sin(a), a + std::numbers::pi};
      std::vector<int32_t> ids;
      const LaserScan scan = SimulateLaser(scene, robot, LaserModel{}, rng, &ids);
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] != 1) continue;
        ++on_object;
        dropped += scan.ranges[i] >= scan.range_max;
      }
    }
    // The fan shows only its 4 cm pole at laser height, so it gets the fewest beams.
    ASSERT_GT(on_object, 1000) << type;
    // Four binomial standard deviations at the fan's count.
    EXPECT_NEAR(static_cast<double>(dropped) / on_object, expected, 0.06) << type;
  }
}

TEST(SimulatedLaser, GroundTruthIdsAreRightAtObjectEdges) {
  World lab = EmptyLab();
  const Pose2 box_pose{4.0, 4.0, 0.3};
  lab.AddObject(*FindType("box_large"), box_pose);
  const Scene scene(lab, 0.0);
  LaserModel laser;
  laser.noise_sigma_m = 0.0;
  std::mt19937_64 rng(1);
  std::vector<int32_t> ids;
  const Pose2 robot{2.0, 3.3, 0.2};
  const LaserScan scan = SimulateLaser(scene, robot, laser, rng, &ids);
  const Part footprint = Part::Rectangle(0, 0, 0.60, 0.40);
  const Pose2 box_from_world = box_pose.Inverse();
  int edges = 0;
  for (std::size_t i = 0; i + 1 < ids.size(); ++i) {
    if ((ids[i] == 1) == (ids[i + 1] == 1)) continue;
    ++edges;
    for (std::size_t j : {i, i + 1}) {
      const double a = robot.theta + scan.BeamAngle(j);
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      // Walk the beam in 2 mm steps: it enters the box exactly when its id says so.
      bool entered = false;
      for (double t = 0.0; t < scan.ranges[j] + 0.01 && !entered; t += 0.002) {
        entered = PartContains(footprint, box_from_world * Eigen::Vector2d(robot.translation() + t * dir));
      }
      EXPECT_EQ(entered, ids[j] == 1) << "beam " << j;
    }
  }
  EXPECT_EQ(edges, 2);  // the box is seen as one run of beams
}

TEST(SimulatedCamera, DepthOfAKnownBoxFaceMatchesItsDistance) {
  World lab = EmptyLab();
  lab.AddObject(*FindType("box_large"), {4.0, 4.0, 0.0});  // front face at x = 3.7, 0.45 m high
  const Scene scene(lab, 0.0);
  CameraModel camera;
  camera.width = 160;
  camera.height = 120;
  camera.tilt_down_deg = 0.0;
  camera.mount_z_m = 0.25;
  std::mt19937_64 rng(5);
  std::vector<int32_t> ids;
  const Pose2 robot{1.7, 4.0, 0.0};  // camera at x = 1.8: 1.9 m from the face
  const RgbdImage image = SimulateCamera(scene, robot, camera, 1.0, rng, &ids);
  ASSERT_EQ(image.depth_le16.size(), 2u * 160 * 120);
  std::vector<double> depths;
  for (uint32_t v = 55; v < 65; ++v) {
    for (uint32_t u = 75; u < 85; ++u) {
      EXPECT_EQ(ids[v * 160 + u], 1);
      depths.push_back(image.DepthMm(u, v) / 1000.0);
    }
  }
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  EXPECT_NEAR(depths[depths.size() / 2], 1.9, 0.01);
  // Above the box the camera sees the far wall (x = 7.95), beyond the usable depth: no depth.
  EXPECT_EQ(ids[5 * 160 + 80], kStaticStructure);
  EXPECT_EQ(image.DepthMm(80, 5), 0);
  // The box is cardboard brown, the wall pale.
  const std::size_t centre = 3 * (60 * 160 + 80);
  EXPECT_GT(image.rgb[centre], image.rgb[centre + 2] + 30);
}

TEST(SimulatedOdometry, DriftsWhenNoisyAndIsExactWithoutNoise) {
  const std::vector<Eigen::Vector2d> square = {{3, 0}, {3, 3}, {0, 3}, {0, 0}};
  const std::vector<TimedPose> path = FollowWaypoints({0, 0, 0}, square, MotionLimits{});
  Odometry exact({0, 0, 0}, path.front().pose, 1), noisy(OdometryModel{}, path.front().pose, 1);
  for (std::size_t i = 1; i < path.size(); ++i) {
    exact.Step(path[i - 1].pose, path[i].pose);
    noisy.Step(path[i - 1].pose, path[i].pose);
  }
  EXPECT_NEAR(exact.pose().x, path.back().pose.x, 1e-9);
  EXPECT_NEAR(exact.pose().y, path.back().pose.y, 1e-9);
  const double drift = (noisy.pose().translation() - path.back().pose.translation()).norm();
  EXPECT_GT(drift, 0.005);  // 12 m of driving with 2 % noise
  EXPECT_LT(drift, 1.5);
}

TEST(SimulatedOdometry, ErrorModelsAreSystematicWhereTheySaySo) {
  const std::vector<Eigen::Vector2d> line = {{10, 0}};
  const std::vector<TimedPose> path = FollowWaypoints({0, 0, 0}, line, MotionLimits{});
  auto drive = [&](const std::string& model) {
    Odometry odometry(*OdometryByName(model), path.front().pose, 5);
    for (std::size_t i = 1; i < path.size(); ++i) odometry.Step(path[i - 1].pose, path[i].pose);
    return odometry.pose();
  };
  EXPECT_NEAR(drive("exact").x, 10.0, 1e-9);
  EXPECT_NEAR(drive("scale3").x, 10.3, 0.05) << "3 % too long";
  EXPECT_NEAR(drive("bias").theta, 20.0 * std::numbers::pi / 180.0, 0.05) << "2 degrees per metre";
  EXPECT_EQ(OdometryByName("wobbly").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(SimulatedLaser, TheSickLaserSeesHalfRoundInHalfDegrees) {
  const LaserModel sick = *LaserByName("sick");
  EXPECT_EQ(sick.beams, 361);
  EXPECT_NEAR(sick.angle_min + sick.angle_increment * (sick.beams - 1), std::numbers::pi / 2, 1e-9);
  EXPECT_EQ(LaserByName("hokuyo")->beams, 1081);
  EXPECT_EQ(LaserByName("lidar9000").status().code(), absl::StatusCode::kInvalidArgument);
  World world;
  world.walls.AddRectangle({-5, -5}, {5, 5});
  const Scene scene(world, 0.0);
  std::mt19937_64 rng(1);
  const LaserScan scan = SimulateLaser(scene, {0, 0, 0}, sick, rng, nullptr);
  ASSERT_EQ(scan.ranges.size(), 361u);
  EXPECT_NEAR(scan.ranges[180], 5.0 - world.wall_thickness / 2, 0.05);  // straight ahead
}

}  // namespace
}  // namespace semap::sim
