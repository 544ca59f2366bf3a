// A real server's PerceptionEvents for two simulated days: the second session is
// localised, then reports novelty detections of the objects moved overnight, each on a
// track that was announced before it was used.

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"
#include "tests/e2e/e2e_support.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

// The scenario's frames as they go on the wire, day by day.
std::vector<std::vector<v1::SensorFrame>> WireDays(const sim::ScenarioOptions& options) {
  auto runner = *sim::ScenarioRunner::Create(options);
  std::vector<std::vector<v1::SensorFrame>> days(runner->runs().size());
  while (std::optional<sim::SimFrame> f = runner->Next()) days[f->truth.run].push_back(agent::ToProto(f->frame));
  return days;
}

TEST(PerceptionEvents, ASecondDayIsLocalisedAndReportsTrackedNovelty) {
  TempDir dir;
  auto server = ServerProcess::Start(dir.File("data"));
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  ASSERT_TRUE(client.CreateMap("house", "", 0.0).ok());
  sim::ScenarioOptions options = sim::HouseDays(4, 2);
  options.site_id = "house";
  const std::vector<std::vector<v1::SensorFrame>> days = WireDays(options);

  const Exchange first = StreamAll(client, days[0]);
  ASSERT_EQ(first.summary.frames_accepted, days[0].size());
  for (const v1::PerceptionEvent& e : first.answers) {
    EXPECT_EQ(e.frame_accepted().source(), v1::LOCALISATION_SOURCE_ODOMETRY_AS_MAP_FRAME);
  }
  const Exchange second = StreamAll(client, days[1]);
  ASSERT_EQ(second.summary.frames_accepted, days[1].size());
  int localised = 0, novelty = 0, ended = 0, modelled = 0, recognitions = 0, provisional = 0;
  std::set<uint64_t> ended_tracks, objects;
  std::set<uint64_t> announced, used;
  for (const v1::PerceptionEvent& e : second.events) {
    if (e.has_frame_accepted() && e.frame_accepted().source() == v1::LOCALISATION_SOURCE_LOCALISED) {
      ++localised;
      EXPECT_TRUE(e.frame_accepted().has_map_pose());
      EXPECT_GE(e.frame_accepted().confidence(), 0.3);
    }
    if (e.has_track_started()) announced.insert(e.track_started().track_id());
    if (e.has_detection()) {
      EXPECT_TRUE(announced.contains(e.detection().track_id())) << "track " << e.detection().track_id();
      used.insert(e.detection().track_id());
      novelty += e.detection().source() == "novelty";
      EXPECT_GT(e.detection().points_size(), 0);
    }
    if (e.has_track_ended()) ended_tracks.insert(e.track_ended().track_id());
    if (e.has_recognition() && e.recognition().provisional()) {
      // While a track is live it is recognised every few views (thesis Figure 3.14).
      EXPECT_FALSE(ended_tracks.contains(e.recognition().track_id())) << "track " << e.recognition().track_id();
      EXPECT_GT(e.recognition().views(), 0u);
      ++provisional;
    } else if (e.has_recognition()) {
      // Learning follows the track's end, one step per track.
      ++recognitions;
      EXPECT_TRUE(ended_tracks.contains(e.recognition().track_id())) << "track " << e.recognition().track_id();
      EXPECT_GE(e.recognition().score(), 0.0);
      EXPECT_LE(e.recognition().score(), 1.0);
      if (e.recognition().kept()) {
        EXPECT_GT(e.recognition().object_id(), 0u);
        objects.insert(e.recognition().object_id());
      }
    }
    if (e.has_track_ended() && e.track_ended().views() >= 20) {
      ++ended;
      // A long track carries its graph-of-views: laser words as nodes, joined by edges.
      modelled += e.track_ended().model_views() > 0 && e.track_ended().model_nodes() > 0 &&
                  e.track_ended().model_edges() > 0 && e.track_ended().model_views() <= e.track_ended().views();
    }
  }
  EXPECT_GT(localised, 0.9 * days[1].size());
  EXPECT_GT(novelty, 100);
  EXPECT_GE(used.size(), 5u);
  EXPECT_GE(ended, 5);
  EXPECT_GE(modelled, 0.9 * ended) << modelled << " of " << ended << " long tracks reported a model";
  EXPECT_GE(recognitions, ended) << "every long track should have been learned";
  EXPECT_GT(provisional, 0) << "long tracks should be recognised while they are live";
  EXPECT_GE(objects.size(), 2u);
  EXPECT_LT(objects.size(), static_cast<std::size_t>(recognitions)) << "learning should group some observations";
}

double Distance(const v1::Pose2D& a, const v1::Pose2D& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

// A robot that localises itself (issue 29): the server places its frames where it says
// and answers whether its scan agrees; a stretch of poses half a metre off is told where
// its scans fit, and frames without a scan (its laser off) are placed unchecked.
TEST(PerceptionEvents, ARobotThatLocalisesItselfHearsWhetherItsScansAgree) {
  TempDir dir;
  auto server = ServerProcess::Start(dir.File("data"));
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  ASSERT_TRUE(client.CreateMap("house", "", 0.0).ok());
  sim::ScenarioOptions options = sim::HouseDays(4, 2);
  options.site_id = "house";
  options.laser_rate_hz = 10.0;
  options.own_localiser = sim::ScenarioOptions::OwnLocaliser{};
  const std::vector<std::vector<v1::SensorFrame>> days = WireDays(options);

  const Exchange first = StreamAll(client, days[0]);
  ASSERT_EQ(first.summary.frames_accepted, days[0].size());
  for (std::size_t i = 0; i < first.answers.size(); ++i) {
    const v1::FrameAccepted& accepted = first.answers[i].frame_accepted();
    EXPECT_EQ(accepted.source(), v1::LOCALISATION_SOURCE_ROBOT);
    EXPECT_EQ(accepted.robot_pose_check(), v1::ROBOT_POSE_UNCHECKED);  // its poses define the map
    EXPECT_EQ(Distance(accepted.map_pose(), days[0][i].map_pose().pose()), 0.0);
  }
  std::vector<v1::SensorFrame> second = days[1];
  const std::size_t off_from = second.size() / 2, off_to = off_from + 200, unscanned_to = off_to + 100;
  ASSERT_LT(unscanned_to, second.size());
  std::vector<v1::Pose2D> given;  // before the shift: within centimetres of the truth
  for (std::size_t i = 0; i < second.size(); ++i) {
    given.push_back(second[i].map_pose().pose());
    v1::Pose2D& pose = *second[i].mutable_map_pose()->mutable_pose();
    if (i >= off_from && i < off_to) {  // half a metre to the robot's left
      pose.set_x(pose.x() - 0.5 * std::sin(pose.theta()));
      pose.set_y(pose.y() + 0.5 * std::cos(pose.theta()));
    } else if (i >= off_to && i < unscanned_to) {
      second[i].clear_scan();
    }
  }
  const Exchange exchange = StreamAll(client, second);
  ASSERT_EQ(exchange.summary.frames_accepted, second.size());
  int agrees = 0, disagrees = 0, fits_near = 0;
  for (std::size_t i = 0; i < exchange.answers.size(); ++i) {
    const v1::FrameAccepted& accepted = exchange.answers[i].frame_accepted();
    ASSERT_EQ(accepted.source(), v1::LOCALISATION_SOURCE_ROBOT) << "frame " << i;
    if (i >= off_to && i < unscanned_to) {
      EXPECT_EQ(accepted.robot_pose_check(), v1::ROBOT_POSE_UNCHECKED) << "frame " << i;
      EXPECT_EQ(accepted.confidence(), 0.0);
    } else if (i >= off_from && i < off_to) {
      if (accepted.robot_pose_check() != v1::ROBOT_POSE_DISAGREES) continue;
      ++disagrees;
      fits_near += Distance(accepted.scan_fits_pose(), given[i]) < 0.2;
    } else {
      agrees += accepted.robot_pose_check() == v1::ROBOT_POSE_AGREES;
    }
  }
  const std::size_t given_right = second.size() - (unscanned_to - off_from);
  EXPECT_GE(agrees, 0.95 * given_right) << agrees << " of " << given_right;
  EXPECT_GE(disagrees, 0.9 * (off_to - off_from));
  EXPECT_GE(fits_near, 0.9 * disagrees);
}

}  // namespace
}  // namespace semap::testing
