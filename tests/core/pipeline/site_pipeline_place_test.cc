// How the site pipeline places frames that carry the robot's own pose, and frames without
// a laser scan (issue 29: robots that localise themselves, camera-only robots), on the
// simulated house over two days.

#include <cmath>
#include <iostream>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "core/pipeline/site_pipeline.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"
#include "tests/support/table_top_camera.h"

namespace semap {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// Two days of the house at 10 Hz whose robot sends the pose of its own localiser (2 cm,
// 0.6 degrees) with every frame.
sim::ScenarioOptions SelfLocalisingDays(uint64_t seed) {
  sim::ScenarioOptions options = sim::HouseDays(seed, 2);
  options.laser_rate_hz = 10.0;
  options.own_localiser = sim::ScenarioOptions::OwnLocaliser{};
  return options;
}

bool Within(const Pose2& placed, const Pose2& truth, double metres, double radians) {
  return (placed.translation() - truth.translation()).norm() <= metres &&
         std::abs(NormaliseAngle(placed.theta - truth.theta)) <= radians;
}

// Every frame of the first day through `pipeline`, without its camera images; the later
// days' frames are returned.
std::vector<sim::SimFrame> StreamFirstDay(SitePipeline& pipeline, sim::ScenarioRunner& runner) {
  std::vector<sim::SimFrame> later;
  while (std::optional<sim::SimFrame> f = runner.Next()) {
    if (f->truth.run > 0) {
      later.push_back(std::move(*f));
      continue;
    }
    // What stands in the house on the first day is the map's: its camera frames would
    // only cost time.
    f->frame.rgbd.reset();
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f->frame, f->frame.timestamp);
    EXPECT_TRUE(result.ok()) << result.status();
    if (!result.ok()) break;
    // On an empty site the given poses make the map: nothing to check them against.
    EXPECT_EQ(result->placement, Placement::kRobotPose);
    EXPECT_EQ(result->robot_pose.agreement, RobotPoseAgreement::kUnchecked);
    EXPECT_TRUE(Within(result->map_from_robot, f->frame.map_pose->map_from_robot, 1e-9, 1e-9));
  }
  return later;
}

// The first day defines the map from the robot's poses; on the second it is placed where
// it says from its first frame, its scans agree with the map, and it detects and learns
// as a localised robot does. When its localiser falls silent for the day's last quarter,
// the service's own tracks on from the last given pose, without searching. Seeds 1-5 when
// written: 1736-1737 of 1737 given poses agreed, 42-59 tracks learned, and all 580 frames
// after the silence were within 10 cm and 2 degrees.
TEST(SitePipelinePlace, ARobotThatGivesItsPoseIsPlacedThereAtOnceAndCheckedAgainstTheMap) {
  for (uint64_t seed : {1u, 2u}) {
    auto runner = *sim::ScenarioRunner::Create(SelfLocalisingDays(seed));
    SitePipeline pipeline("sim", SitePipeline::Options{});
    const std::vector<sim::SimFrame> day_two = StreamFirstDay(pipeline, *runner);
    const std::size_t silent_from = day_two.size() * 3 / 4;
    int given = 0, agrees = 0, detections = 0, learned = 0, silent = 0, silent_within = 0;
    for (std::size_t i = 0; i < day_two.size(); ++i) {
      SensorFrame frame = day_two[i].frame;
      if (i >= silent_from) frame.map_pose.reset();
      absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(frame, frame.timestamp);
      ASSERT_TRUE(result.ok()) << result.status();
      learned += static_cast<int>(result->learned.size());
      if (i >= silent_from) {
        ++silent;
        EXPECT_EQ(result->placement, Placement::kLocalised) << "frame " << i << ", seed " << seed;
        silent_within += Within(result->map_from_robot, day_two[i].truth.robot_pose, 0.1, 2 * kDegree);
        continue;
      }
      ++given;
      ASSERT_EQ(result->placement, Placement::kRobotPose);
      // Where the robot says, or where its scan fits within the tolerance of it.
      EXPECT_TRUE(Within(result->map_from_robot, frame.map_pose->map_from_robot, 0.2, 5 * kDegree));
      agrees += result->robot_pose.agreement == RobotPoseAgreement::kAgrees;
      detections += static_cast<int>(result->detections.size());
    }
    std::cout << "seed " << seed << ": " << agrees << " of " << given << " given poses agreed, " << detections
              << " detections, " << learned << " tracks learned; " << silent_within << " of " << silent
              << " frames after the localiser fell silent within 10 cm and 2 degrees\n";
    EXPECT_GE(agrees, 0.95 * given) << "seed " << seed;
    EXPECT_GT(detections, 0) << "seed " << seed;
    EXPECT_GE(learned, 5) << "seed " << seed;
    EXPECT_GE(silent_within, 0.9 * silent) << "seed " << seed;
  }
}

// A robot whose localiser puts it half a metre off: each frame is placed where it says and
// reported, but what its scan would write at the wrong place changes nothing. Seeds 1-5
// when written: 2310-2317 of 2317 frames disagreed, 99 % or more of them with the scan
// found within 0.2 m and 3 degrees of the truth.
TEST(SitePipelinePlace, APoseTheScanContradictsIsReportedAndChangesNothing) {
  auto runner = *sim::ScenarioRunner::Create(SelfLocalisingDays(3));
  SitePipeline pipeline("sim", SitePipeline::Options{});
  const std::vector<sim::SimFrame> day_two = StreamFirstDay(pipeline, *runner);
  const std::size_t cells = pipeline.grid().ObservedCellCount();
  int disagrees = 0, unchanged = 0, detections = 0, fits_near_truth = 0;
  const Pose2 aside{0.0, 0.5, 0.0};
  for (const sim::SimFrame& f : day_two) {
    SensorFrame frame = f.frame;
    frame.map_pose->map_from_robot = frame.map_pose->map_from_robot * aside;
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(frame, frame.timestamp);
    ASSERT_TRUE(result.ok()) << result.status();
    ASSERT_EQ(result->placement, Placement::kRobotPose);
    if (result->robot_pose.agreement != RobotPoseAgreement::kDisagrees) continue;
    ++disagrees;
    detections += static_cast<int>(result->detections.size());
    unchanged += pipeline.grid().ObservedCellCount() == cells;
    fits_near_truth += Within(result->robot_pose.scan_fits, f.truth.robot_pose, 0.2, 3 * kDegree);
  }
  // The contradicted poses are no placement: frames with neither a scan nor a pose after
  // them are not placed either.
  for (std::size_t i = 0; i < 10; ++i) {
    SensorFrame blind = day_two.back().frame;
    blind.sequence += i + 1;
    blind.timestamp += 0.1 * static_cast<double>(i + 1);
    blind.scan.reset();
    blind.map_pose.reset();
    blind.rgbd = RgbdImage{};  // a frame needs one of the three
    blind.rgbd->width = blind.rgbd->height = 1;
    blind.rgbd->depth_le16.assign(2, 0);
    blind.rgbd->rgb.assign(3, 0);
    blind.rgbd->fx = blind.rgbd->fy = 1.0;
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(blind, blind.timestamp);
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_EQ(result->placement, Placement::kNotLocalised);
  }
  std::cout << disagrees << " of " << day_two.size() << " frames half a metre off disagreed, " << fits_near_truth
            << " of them found within 0.2 m and 3 degrees of the truth\n";
  EXPECT_GE(disagrees, 0.9 * day_two.size());
  EXPECT_EQ(detections, 0);
  EXPECT_EQ(unchanged, disagrees);
  EXPECT_GE(fits_near_truth, 0.9 * disagrees);
}

// A robot with only a camera (1.2 m up, tilted down) and poses of its own, on a site a
// laser robot mapped the day before: what stands on the floor has no laser track, so its
// views are tracked by the camera and learned, where the things are. Seeds 1-5 when
// written: 4-15 camera tracks learned, all but one where a thing stood; 8, 9, 7, 7 and 4
// things found.
TEST(SitePipelinePlace, ACameraOnlyRobotLearnsWhatItSeesFromItsOwnPoses) {
  for (uint64_t seed : {1u, 2u}) {
    sim::ScenarioOptions options = SelfLocalisingDays(seed);
    options.camera_only_from_run = 1;
    testing::UseTableTopCamera(options);
    auto runner = *sim::ScenarioRunner::Create(options);
    SitePipeline pipeline("sim", SitePipeline::Options{});
    const std::vector<sim::SimFrame> day_two = StreamFirstDay(pipeline, *runner);
    const std::size_t cells = pipeline.grid().ObservedCellCount();
    int learned = 0, at_a_thing = 0, laser_tracks = 0;
    std::set<int32_t> found;
    for (const sim::SimFrame& f : day_two) {
      ASSERT_FALSE(f.frame.scan.has_value());
      absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f.frame, f.frame.timestamp);
      ASSERT_TRUE(result.ok()) << result.status();
      EXPECT_EQ(result->robot_pose.agreement, RobotPoseAgreement::kUnchecked);
      for (const LearnedTrack& t : result->learned) {
        laser_tracks += t.track_id < kFirstCameraTrackId;
        if (!t.object.sighting) continue;
        ++learned;
        for (const sim::ObjectTruth& o : f.truth.objects) {
          if ((Eigen::Vector2d(o.pose.x, o.pose.y) - t.object.sighting->position).norm() > 0.5) continue;
          ++at_a_thing;
          found.insert(o.id);
          break;
        }
      }
    }
    std::cout << "seed " << seed << ": camera only, " << learned << " tracks learned, " << at_a_thing
              << " where a thing stood; " << found.size() << " things found\n";
    EXPECT_EQ(laser_tracks, 0);
    EXPECT_EQ(pipeline.grid().ObservedCellCount(), cells);  // no scan, no map change
    EXPECT_GE(found.size(), 3u) << "seed " << seed;
    EXPECT_GE(at_a_thing, 0.8 * learned) << "seed " << seed;
  }
}

}  // namespace
}  // namespace semap
