#include "robot-agent/sim/scenario.h"

#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot-agent/frame_to_proto.h"
#include "robot-agent/sim/render.h"
#include "tests/support/temp_dir.h"

namespace semap::sim {
namespace {

using ::testing::HasSubstr;

std::unique_ptr<ScenarioRunner> Runner(const ScenarioOptions& options) {
  absl::StatusOr<std::unique_ptr<ScenarioRunner>> runner = ScenarioRunner::Create(options);
  EXPECT_TRUE(runner.ok()) << runner.status();
  return std::move(*runner);
}

std::string Serialised(ScenarioRunner& runner, int frames) {
  std::string bytes;
  for (int i = 0; i < frames; ++i) {
    std::optional<SimFrame> f = runner.Next();
    if (!f) break;
    bytes += agent::ToProto(f->frame).SerializeAsString();
  }
  return bytes;
}

TEST(Scenario, TheSameSeedGivesByteIdenticalFrames) {
  ScenarioOptions options;
  options.kind = ScenarioKind::kDays;
  options.seed = 7;
  options.rgbd_rate_hz = 10;
  options.camera.width = 64;
  options.camera.height = 48;
  const std::string a = Serialised(*Runner(options), 120), b = Serialised(*Runner(options), 120);
  ASSERT_GT(a.size(), 120u * 1081 * 4);
  EXPECT_EQ(a, b);
  options.seed = 8;
  EXPECT_NE(Serialised(*Runner(options), 120), a);
}

TEST(Scenario, DaysMoveAddAndRemoveObjectsBetweenRuns) {
  ScenarioOptions options;
  options.kind = ScenarioKind::kDays;
  options.seed = 7;
  auto runner = Runner(options);
  ASSERT_EQ(runner->runs().size(), 8u);  // thesis 3.5.2: 8 runs
  std::set<std::string> sessions;
  for (std::size_t r = 0; r < runner->runs().size(); ++r) {
    const RunPlan& plan = runner->runs()[r];
    sessions.insert(plan.session_id);
    EXPECT_TRUE(plan.person);
    if (r == 0) continue;
    std::map<int32_t, Pose2> before;
    for (const Placed& o : runner->runs()[r - 1].objects) before[o.id] = o.pose;
    int moved = 0, added = 0;
    for (const Placed& o : plan.objects) {
      auto it = before.find(o.id);
      if (it == before.end()) {
        ++added;
      } else if ((it->second.translation() - o.pose.translation()).norm() > 1e-9 ||
                 std::abs(it->second.theta - o.pose.theta) > 1e-9) {
        ++moved;
      }
    }
    const int removed = static_cast<int>(before.size() + added - plan.objects.size());
    EXPECT_EQ(added, 1) << "run " << r;
    EXPECT_EQ(removed, 1) << "run " << r;
    // 8 chosen objects are re-placed with new headings; one might land where it stood.
    EXPECT_GE(moved, 7) << "run " << r;
    EXPECT_LE(moved, 8) << "run " << r;
  }
  EXPECT_EQ(sessions.size(), 8u);
}

TEST(Scenario, FramesCarryGroundTruthThatTheWireNeverSees) {
  ScenarioOptions options;
  options.kind = ScenarioKind::kExploration;
  auto runner = Runner(options);
  std::optional<SimFrame> first = runner->Next();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->frame.sequence, 1u);
  EXPECT_EQ(first->truth.beam_ids.size(), first->frame.scan->ranges.size());
  // The map frame is the dock's: the run starts at its origin.
  EXPECT_NEAR(first->truth.robot_pose.x, 0.0, 1e-9);
  EXPECT_NEAR(first->frame.odometry.x, 0.0, 1e-9);
  EXPECT_EQ(first->truth.objects.size(), runner->world().objects.size() + 1);  // and the person
  std::size_t frames = 1;
  uint64_t last_sequence = 1;
  while (std::optional<SimFrame> f = runner->Next()) {
    ++frames;
    EXPECT_EQ(f->frame.sequence, ++last_sequence);
  }
  EXPECT_EQ(frames, runner->total_frames());
}

TEST(Scenario, ApproachAndCircleComesFromSixDirections) {
  ScenarioOptions options;
  options.kind = ScenarioKind::kApproach;
  options.world = "lab";
  options.object_types = {"armchair_red"};
  auto runner = Runner(options);
  ASSERT_EQ(runner->runs().size(), 6u);
  const Eigen::Vector2d stage = runner->world().stage;
  std::vector<double> bearings;
  for (const RunPlan& plan : runner->runs()) {
    const Eigen::Vector2d start = plan.trajectory.front().pose.translation() - stage;
    EXPECT_NEAR(start.norm(), 3.0, 1e-6);
    bearings.push_back(std::atan2(start.y(), start.x()));
    // It ends going round the object 1 m away.
    EXPECT_NEAR((plan.trajectory.back().pose.translation() - stage).norm(), 1.0, 0.01);
    EXPECT_EQ(plan.subject, "armchair_red");
  }
  for (std::size_t i = 1; i < bearings.size(); ++i) {
    EXPECT_NEAR(NormaliseAngle(bearings[i] - bearings[i - 1]), std::numbers::pi / 3, 0.31);
  }
}

TEST(Scenario, SpiralsWindInwardsAroundTheObject) {
  ScenarioOptions options;
  options.kind = ScenarioKind::kSpiral;
  options.world = "lab";
  options.object_types = {"chair_blue", "tripod"};
  auto runner = Runner(options);
  ASSERT_EQ(runner->runs().size(), 4u);  // two per object (thesis 4.4)
  for (const RunPlan& plan : runner->runs()) {
    const Eigen::Vector2d stage = runner->world().stage;
    EXPECT_NEAR((plan.trajectory.front().pose.translation() - stage).norm(), 2.5, 0.01);
    EXPECT_NEAR((plan.trajectory.back().pose.translation() - stage).norm(), 0.7, 0.02);
  }
}

TEST(Scenario, TheWalkingPersonsLegsSwing) {
  const ObjectType& person = **FindType("person");
  const std::vector<Band> a = ShapeAt(person, 0.0), b = ShapeAt(person, 0.3);
  ASSERT_EQ(a[0].parts.size(), 2u);
  EXPECT_GT((a[0].parts[0].centre - b[0].parts[0].centre).norm(), 0.1);
  EXPECT_NEAR(a[0].parts[0].centre.x(), -a[0].parts[1].centre.x(), 1e-12);  // antiphase
}

TEST(World, BundledWorldsLoadAndBadFilesAreExplained) {
  absl::StatusOr<World> house = LoadWorld("house");
  ASSERT_TRUE(house.ok()) << house.status();
  EXPECT_GE(house->objects.size(), 10u);
  EXPECT_GE(house->furniture.size(), 8u);
  EXPECT_GE(MovableTypeNames().size(), 20u);
  testing::TempDir dir;
  testing::WriteFileBytes(dir.File("bad.json"), R"({"walls": [{"points": [{"x": 1}]}]})");
  EXPECT_THAT(std::string(LoadWorld(dir.File("bad.json")).status().message()), HasSubstr("walls[0] has 1 points"));
  testing::WriteFileBytes(dir.File("typo.json"), R"({"objects": [{"type": "armchiar"}]})");
  EXPECT_THAT(std::string(LoadWorld(dir.File("typo.json")).status().message()),
              HasSubstr("objects[0]: unknown object type 'armchiar'"));
  testing::WriteFileBytes(dir.File("broken.json"), "{ not json");
  EXPECT_EQ(LoadWorld(dir.File("broken.json")).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(LoadWorld("atlantis").status().code(), absl::StatusCode::kNotFound);
}

// The worlds that are not the house: each loads, has a tour and a dock, and can be run
// empty (nothing movable, no person).
TEST(World, TheHallCorridorOfficeAndThesisRoomRunFullAndEmpty) {
  for (const char* name : {"hall", "corridor", "office", "thesis-room"}) {
    absl::StatusOr<World> world = LoadWorld(name);
    ASSERT_TRUE(world.ok()) << world.status();
    EXPECT_GE(world->tour.size(), 5u) << name;
    EXPECT_GE(world->objects.size(), 4u) << name;
    ScenarioOptions options;
    options.world = name;
    options.kind = ScenarioKind::kDays;
    options.runs = 2;
    options.laser_rate_hz = 2.0;
    options.objects = false;
    options.person = false;
    auto runner = Runner(options);
    for (const RunPlan& plan : runner->runs()) {
      EXPECT_TRUE(plan.objects.empty()) << name;
      EXPECT_FALSE(plan.person) << name;
    }
    std::optional<SimFrame> frame = runner->Next();
    ASSERT_TRUE(frame);
    EXPECT_TRUE(frame->truth.objects.empty()) << name;
  }
}

TEST(Render, DrawsAPicture) {
  ScenarioOptions options;
  auto runner = Runner(options);
  std::optional<SimFrame> frame = runner->Next();
  testing::TempDir dir;
  ASSERT_TRUE(RenderScenario(*runner, *frame, dir.File("house.png")).ok());
  EXPECT_EQ(testing::ReadFileBytes(dir.File("house.png")).substr(1, 3), "PNG");
}

}  // namespace
}  // namespace semap::sim

namespace semap::sim {
namespace {

TEST(Scenario, ALookAfterATourGoesOnWithItsSessionFromWhereItEndedAndLeavesTheToursAlone) {
  ScenarioOptions options;
  options.kind = ScenarioKind::kDays;
  options.runs = 2;
  options.laser_rate_hz = 8;
  auto runner = Runner(options);
  EXPECT_EQ(runner->StartLooks(0, {{1, 1}}).status().code(), absl::StatusCode::kInvalidArgument)
      << "its tour has not been driven yet";
  std::optional<SimFrame> last, f;
  while ((f = runner->Next()) && f->truth.run == 0) last = std::move(f);
  ASSERT_TRUE(last && f);  // f: the first frame of the second tour
  EXPECT_EQ(runner->StartLooks(0, {}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(runner->StartLooks(0, {{NAN, 1}}).status().code(), absl::StatusCode::kInvalidArgument);
  const Pose2 end = runner->TourEnd(0);
  EXPECT_NEAR(end.x, last->truth.robot_pose.x, 1e-9);
  EXPECT_GT(runner->TourLength(0), 20.0);
  const Eigen::Vector2d target(end.x + 1.5, end.y);
  absl::StatusOr<std::size_t> frames = runner->StartLooks(0, {target});
  ASSERT_TRUE(frames.ok()) << frames.status();
  std::vector<SimFrame> looks;
  while (std::optional<SimFrame> look = runner->NextLook()) looks.push_back(std::move(*look));
  ASSERT_EQ(looks.size(), *frames);
  EXPECT_FALSE(runner->NextLook().has_value());
  const SimFrame& first = looks.front();
  EXPECT_EQ(first.frame.session_id, last->frame.session_id) << "the tour's session goes on";
  EXPECT_EQ(first.frame.sequence, last->frame.sequence + 1);
  EXPECT_GT(first.frame.timestamp, last->frame.timestamp);
  EXPECT_EQ(first.truth.run, 0);
  EXPECT_NEAR((first.truth.robot_pose.translation() - last->truth.robot_pose.translation()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((first.frame.odometry.translation() - last->frame.odometry.translation()).norm(), 0.0, 1e-9)
      << "the odometry, drift and all, goes on from the tour's last reading";
  EXPECT_NEAR((looks.back().truth.robot_pose.translation() - target).norm(), 0.0, 0.02) << "it drove there";
  for (std::size_t i = 1; i < looks.size(); ++i) {
    EXPECT_EQ(looks[i].frame.sequence, looks[i - 1].frame.sequence + 1);
  }
  // The second tour is as it would have been without the look, frame for frame.
  auto untouched = Runner(options);
  std::optional<SimFrame> g;
  while ((g = untouched->Next()) && g->truth.run == 0) {
  }
  std::size_t compared = 0;
  for (; f && g; f = runner->Next(), g = untouched->Next(), ++compared) {
    ASSERT_EQ(agent::ToProto(f->frame).SerializeAsString(), agent::ToProto(g->frame).SerializeAsString())
        << "frame " << compared << " of the second tour";
  }
  EXPECT_FALSE(f.has_value() || g.has_value());
  EXPECT_EQ(compared, runner->runs()[1].trajectory.size());
}

}  // namespace
}  // namespace semap::sim
