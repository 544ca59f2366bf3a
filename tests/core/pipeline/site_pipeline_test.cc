#include "core/pipeline/site_pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot-agent/sim/room_scenario.h"

namespace semap {
namespace {

using ::testing::HasSubstr;

std::vector<SensorFrame> Frames(int n) {
  sim::RoomScenario room;
  room.frames = n;
  return sim::RoomFrames(room, "lab", "run");
}

TEST(SitePipeline, AcceptsFramesInSequenceAndCountsThem) {
  SitePipeline pipeline("lab", SitePipeline::Options{});
  for (const SensorFrame& frame : Frames(5)) {
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(frame, 1000.0);
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_EQ(result->sequence, frame.sequence);
    EXPECT_EQ(result->placement, Placement::kOdometryAsMapFrame);
    EXPECT_DOUBLE_EQ(result->map_from_robot.x, frame.odometry.x);
  }
  const SessionRecord& session = pipeline.sessions().at("run");
  EXPECT_EQ(session.frames_accepted, 5u);
  EXPECT_EQ(session.last_sequence, 5u);
  EXPECT_EQ(session.robot_id, "sim-room");
  EXPECT_GT(pipeline.grid().ObservedCellCount(), 1000u);
}

TEST(SitePipeline, RejectsReplayedSequenceNumbersWithoutTouchingTheMap) {
  SitePipeline pipeline("lab", SitePipeline::Options{});
  std::vector<SensorFrame> frames = Frames(3);
  for (const SensorFrame& frame : frames) ASSERT_TRUE(pipeline.ProcessFrame(frame, 0).ok());
  const std::size_t cells = pipeline.grid().ObservedCellCount();
  pipeline.mutable_grid().ClearDirtyTiles();

  SensorFrame replay = frames[1];
  replay.odometry.x += 0.7;  // would map something new if it were applied
  const absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(replay, 0);
  EXPECT_EQ(result.status().code(), absl::StatusCode::kAlreadyExists);
  EXPECT_THAT(std::string(result.status().message()),
              HasSubstr("sequence 2 is not after the last accepted sequence 3"));
  EXPECT_EQ(pipeline.grid().ObservedCellCount(), cells);
  EXPECT_TRUE(pipeline.grid().DirtyTiles().empty());
  EXPECT_EQ(pipeline.sessions().at("run").frames_rejected, 1u);
  EXPECT_EQ(pipeline.sessions().at("run").frames_accepted, 3u);
}

TEST(SitePipeline, RejectsInvalidFramesTimeGoingBackAndForeignSites) {
  SitePipeline pipeline("lab", SitePipeline::Options{});
  std::vector<SensorFrame> frames = Frames(3);
  ASSERT_TRUE(pipeline.ProcessFrame(frames[1], 0).ok());

  SensorFrame earlier = frames[2];
  earlier.timestamp = frames[1].timestamp - 1.0;
  EXPECT_THAT(std::string(pipeline.ProcessFrame(earlier, 0).status().message()),
              HasSubstr("time must not go backwards"));

  SensorFrame bad = frames[2];
  bad.scan.ranges[3] = -1.0f;
  EXPECT_EQ(pipeline.ProcessFrame(bad, 0).status().code(), absl::StatusCode::kInvalidArgument);

  SensorFrame elsewhere = frames[2];
  elsewhere.site_id = "house";
  EXPECT_THAT(std::string(pipeline.ProcessFrame(elsewhere, 0).status().message()),
              HasSubstr("this stream feeds site 'lab'"));
  EXPECT_EQ(pipeline.sessions().at("run").frames_rejected, 3u);
  EXPECT_TRUE(pipeline.ProcessFrame(frames[2], 0).ok());  // the stream goes on
}

TEST(SitePipeline, AnInvalidFirstFrameCreatesNoSession) {
  SitePipeline pipeline("lab", SitePipeline::Options{});
  SensorFrame bad = Frames(1)[0];
  bad.scan.ranges.clear();
  EXPECT_FALSE(pipeline.ProcessFrame(bad, 0).ok());
  EXPECT_TRUE(pipeline.sessions().empty());
  EXPECT_TRUE(pipeline.DirtySessions().empty());
  EXPECT_EQ(pipeline.grid().ObservedCellCount(), 0u);
}

}  // namespace
}  // namespace semap
