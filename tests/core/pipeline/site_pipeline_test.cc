#include "core/pipeline/site_pipeline.h"

#include <algorithm>
#include <set>
#include <string>
#include <functional>
#include <iostream>
#include <numbers>

#include "absl/strings/str_cat.h"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot-agent/sim/room_scenario.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"
#include "core/memory/object_queries.h"
#include "tests/support/table_top_camera.h"
#include "tests/support/temp_dir.h"

namespace semap {
namespace {

using ::testing::HasSubstr;

constexpr double kDegree = std::numbers::pi / 180.0;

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
  bad.scan->ranges[3] = -1.0f;
  EXPECT_EQ(pipeline.ProcessFrame(bad, 0).status().code(), absl::StatusCode::kInvalidArgument);

  SensorFrame elsewhere = frames[2];
  elsewhere.site_id = "house";
  EXPECT_THAT(std::string(pipeline.ProcessFrame(elsewhere, 0).status().message()),
              HasSubstr("this stream feeds site 'lab'"));
  EXPECT_EQ(pipeline.sessions().at("run").frames_rejected, 3u);
  EXPECT_TRUE(pipeline.ProcessFrame(frames[2], 0).ok());  // the stream goes on
}

TEST(SitePipeline, AFrameThatWouldGrowTheMapBeyondItsSideIsOutOfRangeAndChangesNothing) {
  SitePipeline pipeline("lab", SitePipeline::Options{});
  std::vector<SensorFrame> frames = Frames(3);
  ASSERT_TRUE(pipeline.ProcessFrame(frames[0], 0).ok());
  const std::size_t tiles = pipeline.grid().TileCount();
  pipeline.mutable_grid().ClearDirtyTiles();

  SensorFrame far_away = frames[1];
  far_away.odometry.x = 200000.0;  // 200 km: a client's bug, not a building
  const absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(far_away, 0);
  EXPECT_EQ(result.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(result.status().message()), HasSubstr("odometry puts the sensor at (200000"));
  EXPECT_THAT(std::string(result.status().message()), HasSubstr("at most 500 m"));
  EXPECT_EQ(pipeline.grid().TileCount(), tiles);
  EXPECT_TRUE(pipeline.grid().DirtyTiles().empty());
  EXPECT_EQ(pipeline.sessions().at("run").frames_rejected, 1u);
  EXPECT_TRUE(pipeline.ProcessFrame(frames[2], 0).ok());  // the stream goes on
}

TEST(SitePipeline, TheSessionThatDefinedTheMapKeepsItsRoleAcrossARestart) {
  std::vector<SensorFrame> frames = Frames(6);
  SitePipeline before("lab", SitePipeline::Options{});
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(before.ProcessFrame(frames[i], 0).ok());
  ASSERT_TRUE(before.sessions().at("run").defines_map_frame);
  ASSERT_TRUE(before.sessions().at("run").placed);
  // A restart: a new pipeline restores the map and the sessions as storage keeps them.
  SitePipeline after("lab", SitePipeline::Options{});
  for (const OccupancyGrid::TileKey& key : before.grid().TileKeys()) {
    after.mutable_grid().RestoreTile(key, *before.grid().FindTile(key));
  }
  for (const auto& [id, record] : before.sessions()) after.RestoreSession(record);
  absl::StatusOr<FrameResult> next = after.ProcessFrame(frames[3], 0);
  ASSERT_TRUE(next.ok()) << next.status();
  EXPECT_EQ(next->placement, Placement::kOdometryAsMapFrame);  // not a stranger to localise
  EXPECT_DOUBLE_EQ(next->map_from_robot.x, frames[3].odometry.x);
  EXPECT_DOUBLE_EQ(next->confidence, 1.0);
  // A session that has not been seen yet is one to localise.
  SensorFrame stranger = frames[4];
  stranger.session_id = "other";
  EXPECT_NE(after.ProcessFrame(stranger, 0)->placement, Placement::kOdometryAsMapFrame);
}

// The server clock of the run before the restart, and of the one after it.
constexpr double kBeforeRestart = 1000.0, kAfterRestart = 2000.0;

// Two days of the house, until, at a frame of the second (localised in the first day's
// map), a track has been open for at least twice the views learning needs, and a track
// that learning took began and ended since the oldest open one began: a replay from there
// ends a track learning would take, and cut late it holds one too. (A replay is perceived
// against the map as it stands: in the session that defines the map, a thing first seen
// on new ground, which the scans after it may have mapped as structure, is not found
// again, so the first day is no place to test it.) The frames of the second day.
std::vector<SensorFrame> ExploreUntilATrackIsOpen(SitePipeline& pipeline) {
  sim::ScenarioOptions scenario;
  scenario.kind = sim::ScenarioKind::kDays;
  scenario.runs = 2;
  scenario.seed = 3;
  scenario.laser_rate_hz = 8.0;
  auto runner = *sim::ScenarioRunner::Create(scenario);
  const uint64_t long_enough = 2 * static_cast<uint64_t>(SitePipeline::Options{}.min_views_to_learn);
  std::vector<SensorFrame> frames;
  std::string first_day;
  uint64_t latest_learned_start = 0;  // the first frame of the latest track learned
  for (std::optional<sim::SimFrame> f = runner->Next(); f; f = runner->Next()) {
    if (first_day.empty()) first_day = f->frame.session_id;
    if (f->frame.session_id != first_day && !frames.empty() && frames.back().session_id == first_day) {
      pipeline.EndSessionTracks(first_day, kBeforeRestart);
      frames.clear();
      latest_learned_start = 0;
    }
    frames.push_back(f->frame);
    frames.back().site_id = pipeline.site_id();
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(frames.back(), kBeforeRestart);
    EXPECT_TRUE(result.ok()) << result.status();
    if (!result.ok()) break;
    for (const LearnedTrack& learned : result->learned) {
      for (const Track& track : result->tracks_ended) {
        if (track.id == learned.track_id) latest_learned_start = track.views.front().sequence;
      }
    }
    const SessionRecord& session = pipeline.sessions().at(frames.back().session_id);
    if (session.session_id != first_day && session.replay_from + long_enough <= session.last_sequence &&
        latest_learned_start >= session.replay_from) {
      break;
    }
  }
  return frames;
}

// A restart: a new pipeline restores the map (with its return counts) and the sessions as
// storage keeps them.
void Restore(const SitePipeline& from, SitePipeline& to) {
  for (const OccupancyGrid::TileKey& key : from.grid().TileKeys()) {
    to.mutable_grid().RestoreTile(key, *from.grid().FindTile(key));
    to.mutable_grid().RestoreTileCounts(key, *from.grid().FindTileCounts(key));
  }
  for (const auto& [id, record] : from.sessions()) to.RestoreSession(record);
  to.mutable_grid().ClearDirtyTiles();
}

// Whether any of the tracks ended has a model learning would take.
bool EndsALearnableTrack(const FrameResult& result) {
  return std::any_of(result.models_ended.begin(), result.models_ended.end(), [](const TrackModel& m) {
    return m.views >= SitePipeline::Options{}.min_views_to_learn;
  });
}

TEST(SitePipeline, AfterARestartTheFramesFromTheOldestOpenTracksFirstAreReplayedNotMappedOrBookedAgain) {
  SitePipeline before("house", SitePipeline::Options{});
  const std::vector<SensorFrame> frames = ExploreUntilATrackIsOpen(before);
  const SessionRecord stored = before.sessions().at(frames.back().session_id);
  ASSERT_LT(stored.replay_from, stored.last_sequence) << "no track was open at the last frame";
  const std::size_t first = frames.size() - (stored.last_sequence - stored.replay_from + 1);
  ASSERT_EQ(frames[first].sequence, stored.replay_from);

  SitePipeline after("house", SitePipeline::Options{});
  Restore(before, after);
  EXPECT_TRUE(after.ReplaysOnResume(stored.session_id));
  // A frame before the oldest open track's first is stored and needed by nothing, and a
  // frame later than the stored last one in time is not one that was stored.
  EXPECT_EQ(after.ProcessFrame(frames[first - 1], kAfterRestart).status().code(), absl::StatusCode::kAlreadyExists);
  SensorFrame from_the_future = frames[first];
  from_the_future.timestamp = stored.last_timestamp + 1e6;
  EXPECT_EQ(after.ProcessFrame(from_the_future, kAfterRestart).status().code(), absl::StatusCode::kAlreadyExists);
  bool ended_learnable = false;
  for (std::size_t i = first; i < frames.size(); ++i) {
    absl::StatusOr<FrameResult> replayed = after.ProcessFrame(frames[i], kAfterRestart);
    ASSERT_TRUE(replayed.ok()) << replayed.status();
    EXPECT_TRUE(replayed->replayed);
    // The session was tracking when it was stored: it tracks on from there, unsearched.
    EXPECT_EQ(replayed->placement, Placement::kLocalised) << "frame " << frames[i].sequence;
    EXPECT_TRUE(replayed->learned.empty()) << "a track ending in a replay was learned before the restart";
    ended_learnable |= EndsALearnableTrack(*replayed);
  }
  EXPECT_TRUE(ended_learnable) << "no track long enough to learn ended in the replay: the check above proves nothing";
  EXPECT_TRUE(after.HasOpenTracks()) << "the open tracks are rebuilt";
  EXPECT_FALSE(after.ReplaysOnResume(stored.session_id)) << "this server now holds the session's tracks";
  EXPECT_TRUE(after.grid().DirtyTiles().empty()) << "a replayed frame maps nothing again";
  EXPECT_EQ(after.sessions().at(stored.session_id).frames_accepted, stored.frames_accepted);
  EXPECT_EQ(after.sessions().at(stored.session_id).last_sequence, stored.last_sequence);
  EXPECT_DOUBLE_EQ(after.sessions().at(stored.session_id).last_frame_at, kBeforeRestart);
  // Once replayed, a frame is not replayed again in this run.
  EXPECT_EQ(after.ProcessFrame(frames[first], kAfterRestart).status().code(), absl::StatusCode::kAlreadyExists);
}

TEST(SitePipeline, AStreamCutWhileItReplaysLearnsNothingAndTheNextReplaysFromTheSameFrame) {
  SitePipeline before("house", SitePipeline::Options{});
  const std::vector<SensorFrame> frames = ExploreUntilATrackIsOpen(before);
  const SessionRecord stored = before.sessions().at(frames.back().session_id);
  ASSERT_LT(stored.replay_from, stored.last_sequence);
  const std::size_t first = frames.size() - (stored.last_sequence - stored.replay_from + 1);

  SitePipeline after("house", SitePipeline::Options{});
  Restore(before, after);
  for (std::size_t i = first; i + 1 < frames.size(); ++i) ASSERT_TRUE(after.ProcessFrame(frames[i], kAfterRestart).ok());
  // The replaying robot is fed, though its session's last stored frame is a restart ago:
  // the idle sweeper leaves its tracks alone.
  EXPECT_TRUE(after.EndIdleSessionTracks(kAfterRestart + 1.0).empty());
  EXPECT_TRUE(after.HasOpenTracks());
  const FrameResult cut = after.EndSessionTracks(stored.session_id, kAfterRestart);
  EXPECT_TRUE(EndsALearnableTrack(cut)) << "the cut ends a track long enough to learn";
  EXPECT_TRUE(cut.learned.empty()) << "partial tracks of a replay are not learned";
  EXPECT_EQ(after.sessions().at(stored.session_id).replay_from, stored.replay_from);
  EXPECT_TRUE(after.ReplaysOnResume(stored.session_id));
  absl::StatusOr<FrameResult> again = after.ProcessFrame(frames[first], kAfterRestart);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_TRUE(again->replayed);
  // A stream that ends after its replay ends its tracks as any does: nothing is left to
  // replay after a later restart.
  for (std::size_t i = first + 1; i < frames.size(); ++i) {
    ASSERT_TRUE(after.ProcessFrame(frames[i], kAfterRestart).ok());
  }
  after.EndSessionTracks(stored.session_id, kAfterRestart);
  const SessionRecord& ended = after.sessions().at(stored.session_id);
  EXPECT_EQ(ended.replay_from, ended.last_sequence + 1);
}

TEST(SitePipeline, ASilentSessionGivesUpItsStateAndGoesOnWhereItWasWhenItComesBack) {
  SitePipeline::Options options;
  options.forget_session_state_s = 60.0;
  SitePipeline pipeline("lab", options);
  std::vector<SensorFrame> frames = Frames(4);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(pipeline.ProcessFrame(frames[i], 1000.0).ok());
  EXPECT_EQ(pipeline.sessions_with_state(), 1u);
  pipeline.EndIdleSessionTracks(1030.0);
  EXPECT_EQ(pipeline.sessions_with_state(), 1u);  // silent, not yet for long
  pipeline.EndIdleSessionTracks(1061.0);
  EXPECT_EQ(pipeline.sessions_with_state(), 0u);
  absl::StatusOr<FrameResult> back = pipeline.ProcessFrame(frames[3], 1100.0);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->placement, Placement::kOdometryAsMapFrame);  // still the map-defining session
  EXPECT_EQ(pipeline.sessions().at("run").frames_accepted, 4u);
}

TEST(SitePipeline, OneSessionMoreThanItHoldsStateForIsRefusedUntilOneIsForgotten) {
  SitePipeline::Options options;
  options.max_sessions_with_state = 2;
  options.forget_session_state_s = 60.0;
  SitePipeline pipeline("lab", options);
  std::vector<SensorFrame> frames = Frames(3);
  auto of_session = [&](int i, const std::string& session) {
    SensorFrame f = frames[i];
    f.session_id = session;
    return f;
  };
  ASSERT_TRUE(pipeline.ProcessFrame(of_session(0, "a"), 1000.0).ok());
  ASSERT_TRUE(pipeline.ProcessFrame(of_session(0, "b"), 1000.0).ok());
  const absl::Status refused = pipeline.ProcessFrame(of_session(0, "c"), 1000.0).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(refused.message()), HasSubstr("perceiving for 2 sessions"));
  EXPECT_TRUE(pipeline.ProcessFrame(of_session(1, "a"), 1001.0).ok());  // known sessions go on
  pipeline.EndIdleSessionTracks(1070.0);  // both silent for over a minute
  EXPECT_TRUE(pipeline.ProcessFrame(of_session(1, "c"), 1071.0).ok());
}

TEST(SitePipeline, AnInvalidFirstFrameCreatesNoSession) {
  SitePipeline pipeline("lab", SitePipeline::Options{});
  SensorFrame bad = Frames(1)[0];
  bad.scan->ranges.clear();
  EXPECT_FALSE(pipeline.ProcessFrame(bad, 0).ok());
  EXPECT_TRUE(pipeline.sessions().empty());
  EXPECT_TRUE(pipeline.DirtySessions().empty());
  EXPECT_EQ(pipeline.grid().ObservedCellCount(), 0u);
}

}  // namespace
}  // namespace semap

namespace semap {
namespace {

// Two days in the house: the first session defines the map frame; the second starts with
// no placement, is localised in the map the first built, and only then maps and detects.
TEST(SitePipeline, ASecondSessionIsLocalisedBeforeItChangesTheMap) {
  sim::ScenarioOptions options = sim::HouseDays(9, 2);
  // Exact odometry: the first session's frame, which becomes the map frame, is then the
  // true (dock) frame, so the second session's placements can be checked against truth.
  options.odometry = {0.0, 0.0, 0.0};
  auto runner = *sim::ScenarioRunner::Create(options);
  SitePipeline pipeline("sim", SitePipeline::Options{});
  int day_two = 0, not_localised = 0, localised = 0, within = 0, detections_unplaced = 0;
  int models = 0, long_models = 0, recurring = 0;
  std::size_t cells_before_day_two = 0;
  while (std::optional<sim::SimFrame> f = runner->Next()) {
    if (f->truth.run == 1 && day_two == 0) cells_before_day_two = pipeline.grid().ObservedCellCount();
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f->frame, 0.0);
    ASSERT_TRUE(result.ok()) << result.status();
    if (f->truth.run == 0) {
      ASSERT_EQ(result->placement, Placement::kOdometryAsMapFrame);
      continue;
    }
    ++day_two;
    for (const TrackModel& m : result->models_ended) {
      ++models;
      EXPECT_GT(m.views, 0);
      EXPECT_GE(m.graph.nodes().size(), 1u);
      if (m.views < 20) continue;
      ++long_models;
      // The TLD is built to be invariant to the viewpoint (thesis 4.3.2): over a long
      // track its words come back, so the model holds fewer TLD words than views.
      const auto tld_words = std::count_if(m.graph.nodes().begin(), m.graph.nodes().end(),
                                           [](const Word& w) { return w.type == DescriptorType::kTld; });
      recurring += tld_words < m.views;
    }
    if (result->placement == Placement::kNotLocalised) {
      ++not_localised;
      detections_unplaced += static_cast<int>(result->detections.size());
      if (localised == 0) {
        EXPECT_EQ(pipeline.grid().ObservedCellCount(), cells_before_day_two);
      }
      continue;
    }
    ASSERT_EQ(result->placement, Placement::kLocalised);
    ++localised;
    const double error = (result->map_from_robot.translation() - f->truth.robot_pose.translation()).norm();
    // 10 cm, not the localiser's own 5 cm (tested on a fixed map): here the session also
    // extends the map it is matched against, and its own small errors feed back (measured:
    // 3-4 cm at first, 8 cm by the end of the run).
    within += error < 0.10;
  }
  EXPECT_GT(not_localised, 0);  // it had to find itself first
  EXPECT_EQ(detections_unplaced, 0);
  EXPECT_GT(localised, 0.9 * day_two);
  EXPECT_GT(within, 0.95 * localised) << within << " of " << localised;
  std::cout << "second session: " << not_localised << " frames before localisation, " << within << " of " << localised
            << " localised frames within 10 cm; " << models << " track models, " << recurring << " of the " << long_models
            << " with 20+ views have fewer TLD words than views\n";
  EXPECT_GE(long_models, 5);
  EXPECT_GE(recurring, 0.8 * long_models);
}

// Frames of a localised robot standing still for 3 s at 40 Hz (its 40th placed frame of
// the house's second day, sent again): how many of them extended the map, as the grid
// counts the scans inserted into it.
int StandingStillFramesThatExtendTheMap(const SitePipeline::Options& options) {
  auto runner = *sim::ScenarioRunner::Create(sim::HouseDays(4, 2));
  SitePipeline pipeline("sim", options);
  std::optional<SensorFrame> last;
  int localised = 0;
  while (std::optional<sim::SimFrame> f = runner->Next()) {
    const FrameResult result = *pipeline.ProcessFrame(f->frame, 0.0);
    last = f->frame;
    if (f->truth.run == 1 && result.placement == Placement::kLocalised && ++localised == 40) break;
  }
  EXPECT_EQ(localised, 40) << "the second session must be localised for a while first";
  int extending = 0;
  for (int i = 1; i <= 120; ++i) {
    const uint32_t inserted_before = pipeline.grid().scans_inserted();
    SensorFrame again = *last;
    again.sequence += i;
    again.timestamp += i * 0.025;
    const FrameResult result = *pipeline.ProcessFrame(again, 0.0);
    EXPECT_EQ(result.placement, Placement::kLocalised) << i;
    extending += pipeline.grid().scans_inserted() != inserted_before;
  }
  return extending;
}

// A localised robot standing still extends the map once a second, not with every frame
// (Options::localised_map_step_m, the motion filter): its next scan shows nothing new.
TEST(SitePipeline, ALocalisedRobotStandingStillExtendsTheMapOnceASecond) {
  SitePipeline::Options filtered;
  const int extending = StandingStillFramesThatExtendTheMap(filtered);
  EXPECT_GE(extending, 2);
  EXPECT_LE(extending, 4) << "3 s standing still";
  SitePipeline::Options every_frame;
  every_frame.localised_map_step_m = 0.0;  // any step is enough: every frame extends it
  EXPECT_EQ(StandingStillFramesThatExtendTheMap(every_frame), 120);
}

// The days scenario of `world` seen by a SICK, as semap-eval localisation runs it.
sim::ScenarioOptions SickDays(const std::string& world, int runs, uint64_t seed) {
  sim::ScenarioOptions options;
  options.world = world;
  options.kind = sim::ScenarioKind::kDays;
  options.runs = runs;
  options.laser_rate_hz = 8.0;
  options.laser = sim::SickLmsLaser();
  options.site_id = "sim";
  options.seed = seed;
  return options;
}

// Streams the first day with exact odometry (it defines the map frame, the dock's), then
// every later day with odometry `odometry` moved to the unknown start `start(run)`, and
// hands each later frame's result to `visit` with its truth.
template <typename Visit>
void StreamDays(SitePipeline& pipeline, sim::ScenarioOptions options, const std::string& odometry,
                const std::function<Pose2(int)>& start, Visit visit) {
  options.odometry = *sim::OdometryByName("exact");
  auto first = *sim::ScenarioRunner::Create(options);
  while (std::optional<sim::SimFrame> f = first->Next()) {
    if (f->truth.run != 0) break;
    ASSERT_TRUE(pipeline.ProcessFrame(f->frame, 0.0).ok());
  }
  options.odometry = *sim::OdometryByName(odometry);
  auto later = *sim::ScenarioRunner::Create(options);
  later->SkipToRun(1);
  while (std::optional<sim::SimFrame> f = later->Next()) {
    f->frame.odometry = start(f->truth.run) * f->frame.odometry;
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f->frame, 0.0);
    ASSERT_TRUE(result.ok()) << result.status();
    visit(*result, f->truth);
  }
}

bool WithinTenCentimetresAndTwoDegrees(const FrameResult& result, const Pose2& truth) {
  return result.placement == Placement::kLocalised &&
         (result.map_from_robot.translation() - truth.translation()).norm() <= 0.10 &&
         std::abs(NormaliseAngle(result.map_from_robot.theta - truth.theta)) <= 2.0 * kDegree;
}

// Along a corridor only door jambs and the end walls fix the robot's place on its length,
// so odometry that reads 3 % long carries a second session off between them, and, as the
// session also extends the map, its error feeds back, unless tracking learns the scale
// where the scan does fix the step (Localiser::Options::scale_*). As semap-eval
// localisation runs it: objects moved between the days and a person walking.
TEST(SitePipeline, ASecondSessionWithOdometryThreePercentLongHoldsAlongACorridor) {
  for (uint64_t seed : {1u, 3u}) {
    SitePipeline pipeline("sim", SitePipeline::Options{});
    int frames = 0, localised = 0, within = 0;
    StreamDays(pipeline, SickDays("corridor", 2, seed), "scale3", [](int) { return Pose2{7.0, -3.0, 0.8}; },
               [&](const FrameResult& result, const sim::FrameTruth& truth) {
                 ++frames;
                 localised += result.placement == Placement::kLocalised;
                 within += WithinTenCentimetresAndTwoDegrees(result, truth.robot_pose);
               });
    std::cout << "corridor, 3 % scale, seed " << seed << ": " << localised << " of " << frames << " frames localised, "
              << within << " of them within 10 cm and 2 degrees\n";
    EXPECT_GT(localised, 0.9 * frames);
    EXPECT_GE(within, 0.95 * localised);
  }
}

// A localised session extends the map onto new ground but never rewrites what the map has
// decided, so that its own errors cannot feed back: day after day the sessions are placed
// as well as the first one after the map's. The office with the SICK and odometry 3 % too
// long, the objects moved every day, the person walking, each day from its own unknown
// start.
TEST(SitePipeline, LaterSessionsAreHeldAsWellAsTheFirstOneAfterTheMaps) {
  constexpr int kDays = 5;
  constexpr int kSettleFrames = 50;  // as semap-eval localisation scores a session
  SitePipeline pipeline("sim", SitePipeline::Options{});
  std::vector<int> frames(kDays, 0), scored(kDays, 0), localised(kDays, 0), within(kDays, 0);
  std::vector<double> error_sum(kDays, 0.0);
  StreamDays(pipeline, SickDays("office", kDays, 2), "scale3",
             [](int run) { return Pose2{3.0 * run - 7.0, 11.0 - 4.0 * run, 1.1 * run}; },
             [&](const FrameResult& result, const sim::FrameTruth& truth) {
               const int run = truth.run;
               if (frames[run]++ < kSettleFrames) return;
               ++scored[run];
               within[run] += WithinTenCentimetresAndTwoDegrees(result, truth.robot_pose);
               if (result.placement != Placement::kLocalised) return;
               ++localised[run];
               error_sum[run] += (result.map_from_robot.translation() - truth.robot_pose.translation()).norm();
             });
  std::vector<double> mean_error(kDays, 0.0);
  for (int run = 1; run < kDays; ++run) {
    mean_error[run] = error_sum[run] / std::max(localised[run], 1);
    std::cout << "office, SICK, 3 % scale, day " << run + 1 << ": " << within[run] << " of " << scored[run]
              << " frames within 10 cm and 2 degrees, mean error " << mean_error[run] << " m\n";
    EXPECT_GE(within[run], 0.95 * scored[run]) << "day " << run + 1;
  }
  // Measured on seed 2: 3.4 cm on day 2, 3.6 cm on day 5.
  EXPECT_LE(mean_error.back(), mean_error[1] + 0.01);
}

// The house on two days with a Kinect at 2 Hz: on the second, moved things are new. Each
// camera view that joins a track lies on a real thing (not the floor, a wall or the
// map's furniture), and long tracks' models hold the camera's words beside the laser's:
// not all of them, for the laser sees all round and the camera only 57 degrees ahead
// (measured on seed 4: 14 of 40).
TEST(SitePipeline, CameraViewsJoinTheLaserTracksOfTheThingsTheyShow) {
  sim::ScenarioOptions options = sim::HouseDays(4, 2);
  options.rgbd_rate_hz = 2.0;
  options.camera.width = 160;  // the segmentation keeps 160 pixels a row at any size
  options.camera.height = 120;
  auto runner = *sim::ScenarioRunner::Create(options);
  SitePipeline::Options pipeline_options;
  SitePipeline pipeline("sim", pipeline_options);
  int camera_views = 0, on_a_thing = 0, long_models = 0, with_camera_words = 0;
  int own_views = 0, own_on_a_thing = 0;  // camera tracks' views
  while (std::optional<sim::SimFrame> f = runner->Next()) {
    // On the first day the movable things are part of the map (only the person is new),
    // so its camera frames are left out: they would only cost time.
    if (f->truth.run == 0) f->frame.rgbd.reset();
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f->frame, 0.0);
    ASSERT_TRUE(result.ok()) << result.status();
    for (const FrameDetection& d : result->detections) {
      if (d.detection.source != DetectionSource::kRgbd) continue;
      EXPECT_NE(d.track_id, 0u);
      const bool camera_track = d.track_id >= kFirstCameraTrackId;
      // Truth is in the map frame of the first day's odometry (2 %): within 0.5 m.
      const bool on = std::any_of(f->truth.objects.begin(), f->truth.objects.end(), [&](const sim::ObjectTruth& o) {
        return (Eigen::Vector2d(o.pose.x, o.pose.y) - d.detection.centroid).norm() < 0.5;
      });
      (camera_track ? own_views : camera_views) += 1;
      (camera_track ? own_on_a_thing : on_a_thing) += on;
    }
    for (const TrackModel& m : result->models_ended) {
      if (m.views < 20) continue;
      ++long_models;
      with_camera_words += std::any_of(m.graph.nodes().begin(), m.graph.nodes().end(),
                                       [](const Word& w) { return w.type == DescriptorType::kSurflet; });
    }
  }
  std::cout << camera_views << " camera views joined tracks, " << on_a_thing << " on a thing; " << with_camera_words
            << " of " << long_models << " long models hold surflet words; " << own_views << " on camera tracks, "
            << own_on_a_thing << " on a thing\n";
  EXPECT_GT(camera_views, 50);
  EXPECT_GT(on_a_thing, 0.9 * camera_views);
  EXPECT_GT(with_camera_words, 0.25 * long_models);
  // Nothing small stands on the tops here: the camera tracks of its own are few (seed 4:
  // 4 views, against 143 on laser tracks).
  EXPECT_LT(own_views, 0.1 * camera_views);
}

// Small things on the house's table, desk and counter, above the laser's plane, and a
// camera 1.2 m up at 2 Hz over two days: the camera tracks them on its own, and each
// camera track learned stands on a surface at a top's height, where a small thing stood.
TEST(SitePipeline, SmallThingsOnTablesAreLearnedFromTheCameraAlone) {
  // Seeds 1-5: 7-10 camera tracks learned, all on a top where a small thing stood, 3-4 of
  // the 5 small things found (seeds 1 and 2: 4). Since camera tracks count every view
  // towards the five a track needs (Options::min_views_to_learn), seeds 1 and 2: 8 and 10
  // learned, all on a top, all 5 found.
  for (uint64_t seed : {1u, 2u}) {
    sim::ScenarioOptions options = sim::HouseDays(seed, 2);
    options.small_things = 5;
    options.laser_rate_hz = 10.0;
    testing::UseTableTopCamera(options);
    auto runner = *sim::ScenarioRunner::Create(options);
    SitePipeline pipeline("sim", SitePipeline::Options{});
    int learned = 0, on_a_top = 0, where_a_small_thing_stood = 0;
    std::set<int32_t> small_things_found;
    std::set<uint64_t> started;  // every track that ends was announced
    while (std::optional<sim::SimFrame> f = runner->Next()) {
      absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f->frame, f->frame.timestamp);
      ASSERT_TRUE(result.ok()) << result.status();
      for (uint64_t id : result->tracks_started) started.insert(id);
      for (const Track& t : result->tracks_ended) {
        EXPECT_TRUE(started.contains(t.id)) << "track " << t.id << " ended, never started; seed " << seed;
      }
      for (const LearnedTrack& t : result->learned) {
        if (t.track_id < kFirstCameraTrackId || !t.object.sighting) continue;
        ++learned;
        const Standing& standing = t.object.sighting->standing;
        const bool on_top = standing.known && standing.support == Support::kSurface &&
                            std::abs(standing.support_height_m - 0.8) < 0.12;  // tops: 0.75-0.9 m
        on_a_top += on_top;
        for (const sim::ObjectTruth& o : f->truth.objects) {
          if (o.elevation_m <= 0.0) continue;
          // Truth is in the map frame of the first day's odometry (2 %): within 0.3 m.
          if ((Eigen::Vector2d(o.pose.x, o.pose.y) - t.object.sighting->position).norm() > 0.3) continue;
          where_a_small_thing_stood += 1;
          small_things_found.insert(o.id);
          break;
        }
      }
    }
    std::cout << "seed " << seed << ": " << learned << " camera tracks learned, " << on_a_top << " on a top, "
              << where_a_small_thing_stood << " where a small thing stood; " << small_things_found.size()
              << " small things found\n";
    EXPECT_GE(small_things_found.size(), 3u) << "seed " << seed;
    EXPECT_GE(on_a_top, 0.8 * learned) << "seed " << seed;
    EXPECT_GE(where_a_small_thing_stood, 0.8 * learned) << "seed " << seed;
  }
}

// Objects are moved between the days of the days scenario (thesis 3.5.2). An object the
// pipeline counts as gone from its last place must really have left it: at that moment
// no true object stands within 0.4 m of where it was last seen.
TEST(SitePipeline, AnObjectCountedGoneHasLeftThePlaceWhereItWasLastSeen) {
  auto runner = *sim::ScenarioRunner::Create(sim::HouseDays(2, 3));
  SitePipeline pipeline("sim", SitePipeline::Options{});
  std::set<ObjectId> judged;
  int gone = 0, still_there = 0, reunited = 0;
  while (std::optional<sim::SimFrame> f = runner->Next()) {
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f->frame, f->frame.timestamp);
    ASSERT_TRUE(result.ok()) << result.status();
    reunited += static_cast<int>(result->object_events.size());
    for (const auto& [id, object] : pipeline.objects().objects()) {
      if (!object.alive() || !pipeline.objects().Missing(id) || !judged.insert(id).second) continue;
      const bool there = std::any_of(f->truth.objects.begin(), f->truth.objects.end(), [&](const sim::ObjectTruth& o) {
        return (Eigen::Vector2d(o.pose.x, o.pose.y) - object.last->position).norm() < 0.4;
      });
      (there ? still_there : gone) += 1;
    }
  }
  std::cout << gone << " objects counted gone had left, " << still_there << " were still there; " << reunited
            << " reunited with where they turned up\n";
  // Seeds 1 to 5: 6 to 13 counted gone, none still there.
  EXPECT_GE(gone, 3);
  EXPECT_LE(still_there, gone / 4);
}

// A room of its own: an 8 m square (the lab's walls, shelf and table), a box and a bin, and
// two free spots 2.5 to 3.9 m from each other and from the box. Nothing else there looks
// like a box.
constexpr char kBoxAndBinRoom[] = R"({
 "name": "box-and-bin",
 "walls": [{"points": [{"x": 0, "y": 0}, {"x": 8, "y": 0}, {"x": 8, "y": 8}, {"x": 0, "y": 8}], "closed": true}],
 "furniture": [{"type": "shelf", "pose": {"x": 4.0, "y": 7.82, "yaw_deg": 0}},
               {"type": "table", "pose": {"x": 0.45, "y": 6.5, "yaw_deg": 90}}],
 "objects": [{"type": "box_medium", "pose": {"x": 2.5, "y": 3.0, "yaw_deg": 0}},
             {"type": "bin_round", "pose": {"x": 5.5, "y": 5.5, "yaw_deg": 0}}],
 "placements": [{"x": 5.5, "y": 3.0, "yaw_deg": 0}, {"x": 2.5, "y": 5.5, "yaw_deg": 0}],
 "dock": {"x": 1.0, "y": 1.0, "yaw_deg": 45},
 "tour": [{"x": 1.0, "y": 1.0}, {"x": 7.0, "y": 1.0}, {"x": 7.0, "y": 7.0}, {"x": 1.5, "y": 7.0},
          {"x": 1.5, "y": 1.0}, {"x": 1.0, "y": 1.0}]
})";

// Seeds whose days go: day one maps the room (what stands still in the session that
// defines the map is structure, never detected while it stays), day two sees the box
// brought to a free spot, day three sees it carried on at least 2.4 m to the other (not
// back to where the map has it) and the bin where it was the day before.
std::vector<std::unique_ptr<sim::ScenarioRunner>> BoxCarriedOnDayThree(const std::string& world, std::size_t count) {
  sim::ScenarioOptions options;
  options.world = world;
  options.kind = sim::ScenarioKind::kDays;
  options.runs = 3;
  options.moved_per_run = 1;
  options.added_per_run = 0;
  options.removed_per_run = 0;
  options.person = false;
  options.laser_rate_hz = 8.0;
  std::vector<std::unique_ptr<sim::ScenarioRunner>> runners;
  for (options.seed = 1; options.seed < 200 && runners.size() < count; ++options.seed) {
    absl::StatusOr<std::unique_ptr<sim::ScenarioRunner>> created = sim::ScenarioRunner::Create(options);
    if (!created.ok()) {
      ADD_FAILURE() << created.status();
      return runners;
    }
    std::unique_ptr<sim::ScenarioRunner> runner = std::move(*created);
    const std::vector<sim::RunPlan>& runs = runner->runs();
    const auto at = [&runs](std::size_t run, std::size_t i) {
      return Eigen::Vector2d(runs[run].objects[i].pose.x, runs[run].objects[i].pose.y);
    };
    if ((at(1, 0) - at(0, 0)).norm() > 1 && (at(2, 0) - at(1, 0)).norm() > 2.4 && (at(2, 0) - at(0, 0)).norm() > 1 &&
        at(2, 1) == at(1, 1)) {
      runners.push_back(std::move(runner));
    }
  }
  return runners;
}

constexpr double kDaySeconds = 86400.0;

// What day three made of the carried box.
struct CarriedBox {
  std::string problem;  // empty: followed, where-is gives its new place, MOVED heard
  double likeness = 0.0;  // of its first re-observation with the box's object
};

void LearnedOnDayThree(const std::vector<LearnedTrack>& learned, const Eigen::Vector2d& new_place,
                       std::vector<ObjectEvent>& events, ObjectMemory::StepResult& first_at_new_place) {
  for (const LearnedTrack& track : learned) {
    events.insert(events.end(), track.object.events.begin(), track.object.events.end());
    const bool there = track.object.sighting && (track.object.sighting->position - new_place).norm() < 0.5;
    if (there && first_at_new_place.object == 0) first_at_new_place = track.object;
  }
}

CarriedBox FollowTheCarriedBox(sim::ScenarioRunner& runner, const SitePipeline::Options& options) {
  // The truth is in the world frame; the map frame is the first session's, the dock's.
  const Pose2 map_from_world = runner.world().dock.Inverse();
  const auto box_on = [&](std::size_t run) {
    const Pose2& pose = runner.runs()[run].objects[0].pose;
    return map_from_world * Eigen::Vector2d(pose.x, pose.y);
  };
  const Eigen::Vector2d old_place = box_on(1), new_place = box_on(2);
  SitePipeline pipeline("sim", options);
  std::set<ObjectId> box_objects;  // the objects last seen at the box after day two
  std::vector<ObjectEvent> events;
  ObjectMemory::StepResult first;  // the first track learned at the new place
  while (std::optional<sim::SimFrame> f = runner.Next()) {
    if (f->truth.run == 2 && box_objects.empty()) {
      for (const auto& [id, object] : pipeline.objects().objects()) {
        if (object.alive() && object.last && (object.last->position - old_place).norm() < 0.5) box_objects.insert(id);
      }
      if (box_objects.empty()) return {"day two learned no object at the box"};
    }
    // The server's clock runs on from day to day, where each run's robot clock starts again.
    const double now = kDaySeconds * f->truth.run + f->frame.timestamp;
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f->frame, now);
    if (!result.ok()) return {result.status().ToString()};
    if (f->truth.run < 2) continue;
    events.insert(events.end(), result->object_events.begin(), result->object_events.end());
    LearnedOnDayThree(result->learned, new_place, events, first);
  }
  LearnedOnDayThree(pipeline.EndSessionTracks(runner.runs()[2].session_id, kDaySeconds * 3).learned, new_place, events,
                    first);
  if (first.object == 0) return {"day three learned nothing at the box's new place"};
  std::set<ObjectId> followed;
  for (ObjectId id : box_objects) {
    if (const LearnedObject* o = pipeline.objects().Find(id)) followed.insert(o->id);
  }
  if (followed.size() != 1) return {absl::StrCat("the box is ", followed.size(), " objects after day three")};
  const LearnedObject& box = *pipeline.objects().Find(*followed.begin());
  CarriedBox out;
  for (const ObjectMemory::Candidate& c : first.candidates) {
    if (pipeline.objects().Find(c.object) == &box) out.likeness = c.likeness;
  }
  const std::vector<RankedPlace> where_is = RankPlaces(box, box.last->seen_at, 1, PlaceOptions{});
  const bool moved_heard = std::any_of(events.begin(), events.end(), [&](const ObjectEvent& e) {
    return e.kind == ObjectEvent::Kind::kMoved && pipeline.objects().Find(e.object) == &box;
  });
  if (pipeline.objects().Find(first.object) != &box) {
    out.problem = absl::StrCat("its first re-observation went to object ", first.object, " by rule ",
                               ObjectMemory::JoinRuleName(first.rule));
  } else if (where_is.empty() || (where_is.front().position - new_place).norm() > 0.5) {
    out.problem = "where-is does not give its new place";
  } else if (!moved_heard) {
    out.problem = "no MOVED for it";
  }
  return out;
}

// Thesis 3.5.2's moved objects, where the choice is obvious: the box is carried and
// turned, the robot sees its old place empty and a box-like thing elsewhere, and nothing
// else in the room is like it. Its first re-observation must follow it: where-is gives
// the new place, and the object's events say MOVED. On the first seven seeds that carry
// it so: its first track there is 0.45 to 0.54 alike its object, three of the seven under
// 0.5, the bar a gone object needs where things cannot be told apart.
TEST(SitePipeline, ABoxCarriedWhereNothingElseLooksLikeItIsFollowedAndHeardToMove) {
  constexpr std::size_t kSeeds = 7;
  testing::TempDir dir;
  testing::WriteFileBytes(dir.File("room.json"), kBoxAndBinRoom);
  std::vector<std::unique_ptr<sim::ScenarioRunner>> runners = BoxCarriedOnDayThree(dir.File("room.json"), kSeeds);
  ASSERT_EQ(runners.size(), kSeeds) << "too few seeds below 200 carry the box on day three";
  const SitePipeline::Options options;
  for (const auto& runner : runners) {
    const CarriedBox box = FollowTheCarriedBox(*runner, options);
    std::cout << "seed " << runner->options().seed << ": likeness " << box.likeness << " " << box.problem << "\n";
    EXPECT_EQ(box.problem, "") << "seed " << runner->options().seed;
  }
}

TEST(SitePipeline, ASessionSilentForLongerThanTheTrackTimeoutHasItsTracksEndedAndLearned) {
  sim::ScenarioOptions options = sim::HouseDays(3, 1);
  options.site_id = "lab";
  auto runner = *sim::ScenarioRunner::Create(options);
  SitePipeline pipeline("lab", SitePipeline::Options{});
  const double now = 1000.0;
  std::set<uint64_t> live;
  for (int i = 0; i < 600; ++i) {
    absl::StatusOr<FrameResult> r = pipeline.ProcessFrame(runner->Next()->frame, now);
    ASSERT_TRUE(r.ok()) << r.status();
    live.insert(r->tracks_started.begin(), r->tracks_started.end());
    for (const Track& t : r->tracks_ended) live.erase(t.id);
  }
  ASSERT_FALSE(live.empty()) << "the test needs tracks open at its end";
  const double timeout = SitePipeline::Options{}.tracker.timeout_s;
  EXPECT_TRUE(pipeline.EndIdleSessionTracks(now + timeout / 2).empty()) << "not silent long enough";
  const std::vector<std::pair<std::string, FrameResult>> ended = pipeline.EndIdleSessionTracks(now + 2 * timeout);
  ASSERT_EQ(ended.size(), 1u);
  std::set<uint64_t> closed;
  for (const Track& t : ended[0].second.tracks_ended) closed.insert(t.id);
  EXPECT_EQ(closed, live);
  EXPECT_FALSE(ended[0].second.learned.empty()) << "long enough tracks are learned";
  EXPECT_TRUE(pipeline.EndIdleSessionTracks(now + 3 * timeout).empty()) << "nothing is left open";
}

}  // namespace
}  // namespace semap
