// Novelty detection (Algorithm 1) and the tracker on the last run of the days, against a
// static map built from the runs before it.

#include "core/perception/novelty_detector.h"

#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/mapping/distance_field.h"
#include "core/mapping/occupancy_grid.h"
#include "core/mapping/static_map.h"
#include "core/perception/tracker.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/sensors.h"
#include "robot-agent/sim/trajectory.h"
#include "robot-agent/sim/truth_mapping.h"
#include "tests/support/sim_detections.h"

namespace semap {
namespace {

struct LastDay {
  LastDay() {
    auto runner = *sim::ScenarioRunner::Create(sim::HouseDays(11));
    frames = sim::MapRunsFromTruth(*runner, static_cast<int>(runner->runs().size()) - 1, map);
    field.Update(map.grid());
  }
  StaticMap map{StaticMap::Options{}};
  DistanceField field{DistanceField::Options{}};
  std::vector<sim::SimFrame> frames;
};

const LastDay& TheLastDay() {
  static const LastDay* day = new LastDay();
  return *day;
}

using testing::Endpoint;
using testing::Endpoints;
using testing::DetectWithTruth;
using testing::MajorityId;

TEST(NoveltyDetector, FindsMovedObjectsAndAlmostNeverWalls) {
  const LastDay& day = TheLastDay();
  const NoveltyDetector detector(NoveltyDetector::Options{});
  // An object is new to the map where its returns land on cells the map holds free.
  int seen = 0, detected = 0, scans = 0, scans_with_wall_detection = 0;
  for (const sim::SimFrame& f : day.frames) {
    const std::vector<Endpoint> endpoints = Endpoints(f);
    std::vector<Eigen::Vector2d> points;
    for (const Endpoint& e : endpoints) points.push_back(e.point);
    const std::vector<PointCluster> clusters = detector.Detect(day.field, points);
    ++scans;
    std::set<int32_t> found;
    bool wall = false;
    for (const PointCluster& c : clusters) {
      const int32_t id = MajorityId(c, endpoints, day.field);
      found.insert(id);
      wall = wall || id == sim::kStaticStructure;
    }
    scans_with_wall_detection += wall;
    // Objects seen with 5 or more returns, and standing off the static map (most of their
    // returns more than the threshold from occupied cells).
    std::map<int32_t, std::pair<int, int>> per_object;  // id -> (returns, returns off the map)
    for (const Endpoint& e : endpoints) {
      if (e.id <= 0) continue;
      per_object[e.id].first++;
      per_object[e.id].second += day.field.Distance(e.point) > 0.2;
    }
    for (const auto& [id, counts] : per_object) {
      if (counts.first < 5 || counts.second * 2 < counts.first) continue;
      ++seen;
      detected += found.contains(id);
    }
  }
  std::cout << "novelty on the last day: moved objects detected in " << detected << " of " << seen
            << " scans that see them; " << scans_with_wall_detection << " of " << scans << " scans detect a wall\n";
  ASSERT_GT(seen, 500);
  EXPECT_GE(detected, 0.95 * seen) << detected << " of " << seen;
  EXPECT_LE(scans_with_wall_detection, 0.01 * scans) << scans_with_wall_detection << " of " << scans;
}

// A wall 2 m ahead of a robot at the origin, mapped from ten scans.
DistanceField WallField() {
  LaserScan scan;
  scan.angle_min = -0.5f;
  scan.angle_increment = 0.01f;
  scan.range_max = 10.0f;
  for (int i = 0; i <= 100; ++i) scan.ranges.push_back(static_cast<float>(2.0 / std::cos(scan.BeamAngle(i))));
  OccupancyGrid grid{OccupancyGrid::Options{}};
  for (int k = 0; k < 10; ++k) grid.InsertScan(Pose2{}, scan);
  DistanceField field{DistanceField::Options{}};
  field.Update(grid);
  return field;
}

// The thesis adds inliers near a cluster's centre for the border of an object standing by
// a wall: with ten endpoints on the wall, three endpoints off it make a detection and two
// do not (Options::min_outliers), however many wall points they would gather.
TEST(NoveltyDetector, AClusterThatIsMostlyWallIsNoDetection) {
  const DistanceField field = WallField();
  const NoveltyDetector detector(NoveltyDetector::Options{});
  auto endpoints_with = [](int outliers) {
    std::vector<Eigen::Vector2d> points;
    for (int i = 0; i < 10; ++i) points.emplace_back(2.0, 0.04 * i);
    for (int i = 0; i < outliers; ++i) points.emplace_back(1.7, 0.15 + 0.03 * i);
    return points;
  };
  EXPECT_TRUE(detector.Detect(field, endpoints_with(2)).empty());
  const std::vector<PointCluster> three = detector.Detect(field, endpoints_with(3));
  ASSERT_EQ(three.size(), 1u);
  EXPECT_EQ(three.front().points.size(), 13u);  // the three and the wall points they gathered
}

// A still robot in the lab (like the real demo_stationary log) watching a box that was
// not there when the map was made, and a person walking back and forth for 20 s.
TEST(Tracker, OneTrackForAStillObjectAndOneForAWalkingPerson) {
  sim::World lab = *sim::LoadWorld("lab");
  const Pose2 robot{2.0, 2.0, 0.785};
  sim::LaserModel laser;
  std::mt19937_64 rng(2);
  StaticMap map{StaticMap::Options{}};
  std::vector<int32_t> ids;
  for (int k = 0; k < 40; ++k) map.InsertScan(robot, sim::SimulateLaser(sim::Scene(lab, 0.0), robot, laser, rng, &ids));
  DistanceField field{DistanceField::Options{}};
  field.Update(map.grid());
  lab.AddObject(*sim::FindType("box_large"), {5.5, 5.5, 0.3});
  const sim::ObjectType& person = **sim::FindType("person");
  const NoveltyDetector detector(NoveltyDetector::Options{});
  Tracker tracker(Tracker::Options{});
  std::map<int32_t, std::set<uint64_t>> tracks_of;
  int frames_with_person = 0;
  for (int k = 0; k < 800; ++k) {
    const double t = k / 40.0;
    const Pose2 walker = sim::WalkerPose(lab.person_path, 0.8, t);
    const sim::Scene scene(lab, t, {{1000, walker, sim::ShapeAt(person, t), person.Reach()}});
    const LaserScan scan = sim::SimulateLaser(scene, robot, laser, rng, &ids);
    sim::SimFrame f;
    f.frame.scan = scan;
    f.truth.robot_pose = robot;
    f.truth.beam_ids = ids;
    const auto [detections, truth] = DetectWithTruth(detector, field, f);
    const Tracker::Update update = tracker.Process(detections, robot, t, k + 1);
    bool person_seen = false;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      tracks_of[truth[i]].insert(update.assigned[i]);
      person_seen = person_seen || truth[i] == 1000;
    }
    frames_with_person += person_seen;
  }
  EXPECT_GT(frames_with_person, 700);
  EXPECT_EQ(tracks_of[1000].size(), 1u);  // the person
  EXPECT_EQ(tracks_of[1].size(), 1u);     // the box
  EXPECT_FALSE(tracks_of.contains(sim::kStaticStructure));
}

}  // namespace
}  // namespace semap
