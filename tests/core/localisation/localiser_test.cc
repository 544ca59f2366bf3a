// Global localisation (thesis 3.4.2) on the simulated house and on real logs.

#include "core/localisation/localiser.h"

#include <cmath>
#include <iostream>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "core/mapping/static_map.h"
#include "robot-agent/replay/carmen_log.h"
#include "robot-agent/sim/room_scenario.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/segment_world.h"
#include "robot-agent/sim/sensors.h"
#include "robot-agent/sim/truth_mapping.h"
#include "robot-agent/sim/world.h"

namespace semap {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct Errors {
  int frames = 0, within = 0;
  int first_localised = -1;
};

// Feeds scans taken at odometry poses; counts, after localisation plus `settle` frames, the
// frames whose estimated pose is within the tolerance of the truth.
class LocalisationRun {
 public:
  LocalisationRun(const OccupancyGrid& map, double tolerance_m, double tolerance_rad, int settle = 20,
                  const Localiser::Options& options = {})
      : tolerance_m_(tolerance_m), tolerance_rad_(tolerance_rad), settle_(settle), field_(DistanceField::Options{}),
        localiser_(options) {
    field_.Update(map);
    free_.Update(map);
  }
  Localiser& localiser() { return localiser_; }
  void Step(const Pose2& odom, const LaserScan& scan, const std::optional<Pose2>& truth) {
    const Localiser::Estimate e = localiser_.Update(odom, scan, field_, free_);
    ++step_;
    if (e.localised && errors_.first_localised < 0) errors_.first_localised = step_;
    if (!truth || errors_.first_localised < 0 || step_ < errors_.first_localised + settle_) return;
    const Pose2 estimated = e.map_from_odom * odom;
    ++errors_.frames;
    errors_.within += (estimated.translation() - truth->translation()).norm() <= tolerance_m_ &&
                      std::abs(NormaliseAngle(estimated.theta - truth->theta)) <= tolerance_rad_;
  }
  const Errors& errors() const { return errors_; }

 private:
  double tolerance_m_, tolerance_rad_;
  int settle_;
  DistanceField field_;
  FreeCells free_;
  Localiser localiser_;
  Errors errors_;
  int step_ = 0;
};

// The house mapped on day one from the true poses; day two streamed with drifting odometry.
struct HouseDays {
  HouseDays() {
    auto runner = *sim::ScenarioRunner::Create(sim::HouseDays(5, 2));
    day_two = sim::MapRunsFromTruth(*runner, 1, map);
  }
  StaticMap map{StaticMap::Options{}};
  std::vector<sim::SimFrame> day_two;
};

const HouseDays& TheHouse() {
  static const HouseDays* house = new HouseDays();
  return *house;
}

void ExpectLocalisedInHouse(const std::optional<Pose2>& guess, const char* what) {
  const HouseDays& house = TheHouse();
  LocalisationRun run(house.map.grid(), 0.05, 1.0 * kDegree);
  if (guess) run.localiser().SetGuess(*guess);
  for (const sim::SimFrame& f : house.day_two) run.Step(f.frame.odometry, *f.frame.scan, f.truth.robot_pose);
  const Errors& e = run.errors();
  std::cout << "house, " << what << ": localised after " << e.first_localised << " scans; " << e.within << " of "
            << e.frames << " later scans within 5 cm and 1 degree\n";
  ASSERT_GE(e.first_localised, 0) << "never localised";
  EXPECT_LT(e.first_localised, 100);
  EXPECT_GE(e.within, 0.95 * e.frames) << e.within << " of " << e.frames;
}

TEST(Localiser, ConvergesOnTheHouseFromAWrongGuessAndTracksTheDrift) {
  // Odometry starts at the truth, so the true transform is the identity: the guess is
  // 0.5 m and 10 degrees off.
  ExpectLocalisedInHouse(Pose2{0.5 * std::cos(0.6), 0.5 * std::sin(0.6), 10 * kDegree}, "0.5 m and 10 degrees off");
}

TEST(Localiser, ConvergesOnTheHouseFromNoGuessAtAll) { ExpectLocalisedInHouse(std::nullopt, "no guess"); }

TEST(Localiser, ConvergesOnTheIntelLabFromAWrongGuess) {
  absl::StatusOr<replay::CarmenLog> log = replay::ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/intel-corrected.log.gz");
  ASSERT_TRUE(log.ok()) << log.status();
  StaticMap map{StaticMap::Options{}};
  for (const replay::LogScan& s : log->scans) map.InsertScan(s.robot_pose, s.scan);
  LocalisationRun run(map.grid(), 0.10, 2.0 * kDegree);
  run.localiser().SetGuess({0.5 * std::cos(2.0), 0.5 * std::sin(2.0), -10 * kDegree});
  for (const replay::LogScan& s : log->scans) run.Step(s.robot_pose, s.scan, s.robot_pose);
  const Errors& e = run.errors();
  std::cout << "intel: localised after " << e.first_localised << " scans; " << e.within << " of " << e.frames
            << " later scans within 10 cm and 2 degrees\n";
  ASSERT_GE(e.first_localised, 0);
  EXPECT_LT(e.first_localised, 200);
  EXPECT_GE(e.within, 0.95 * e.frames);
}

// Issue 4: 95 % of mit-csail.clf's scans within 10 cm and 2 degrees of csail.log's
// corrected poses. This b21's raw odometry errs by 5 degrees RMS between twins (up to 20),
// stalls for four scans at 1581-1584 and then jumps 85 degrees, so this exercises the
// tracking step: a short window, the newest scan's share, and the search that widens
// with the odometry step. The default seed gives 675 of 686 (670 before the matcher's
// Cauchy weights and thinned scans); seeds 2 to 4 gave 665, 661 and 651 then.
TEST(Localiser, LocalisesRawOdometryOfMitCsailOnTheMapOfItsCorrectedTwin) {
  absl::StatusOr<replay::CarmenLog> corrected = replay::ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/csail.log");
  absl::StatusOr<replay::CarmenLog> raw = replay::ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/mit-csail.clf");
  ASSERT_TRUE(corrected.ok() && raw.ok());
  StaticMap map{StaticMap::Options{}};
  std::map<double, Pose2> truth;  // corrected pose by timestamp: every csail.log scan is in mit-csail.clf
  for (const replay::LogScan& s : corrected->scans) {
    map.InsertScan(s.robot_pose, s.scan);
    truth[s.timestamp] = s.robot_pose;
  }
  LocalisationRun run(map.grid(), 0.10, 2.0 * kDegree, 0);
  int matched = 0;
  for (const replay::LogScan& s : raw->scans) {
    auto it = truth.find(s.timestamp);
    matched += it != truth.end();
    run.Step(s.robot_pose, s.scan, it == truth.end() ? std::nullopt : std::optional<Pose2>(it->second));
  }
  const Errors& e = run.errors();
  std::cout << "mit-csail raw odometry: localised after " << e.first_localised << " scans; " << e.within << " of "
            << e.frames << " scans with a corrected twin within 10 cm and 2 degrees (" << matched << " twins)\n";
  EXPECT_EQ(matched, 686);
  ASSERT_GE(e.first_localised, 0);
  EXPECT_GE(e.within, 0.95 * matched);
}

// A dense robot's next scan adds a centimetre of view: its best is probed again only once
// it has moved probe_every_m (or turned probe_every_rad), not at every update, and it is
// placed as well; probed at every update (probe_every_m 0), the same robot pays a probing
// for nearly every update of its confirmations.
TEST(Localiser, ProbesTheSameBestAgainOnlyOnceTheRobotHasMoved) {
  const HouseDays& house = TheHouse();
  auto place = [&](const Localiser::Options& options) {
    LocalisationRun run(house.map.grid(), 0.05, 1.0 * kDegree, /*settle=*/0, options);
    double path_m = 0.0;
    for (std::size_t k = 0; k < house.day_two.size() && !run.localiser().estimate().localised; ++k) {
      const sim::SimFrame& f = house.day_two[k];
      if (k > 0) path_m += (f.frame.odometry.translation() - house.day_two[k - 1].frame.odometry.translation()).norm();
      run.Step(f.frame.odometry, *f.frame.scan, f.truth.robot_pose);
    }
    const Errors& e = run.errors();
    std::cout << "probe_every_m " << options.probe_every_m << ": placed after " << e.first_localised << " updates, "
              << path_m << " m, " << run.localiser().probings() << " probings\n";
    EXPECT_GE(e.first_localised, 0) << "never localised";
    EXPECT_EQ(e.within, e.frames) << "placed off the truth";
    return std::tuple{e.first_localised, run.localiser().probings(), path_m};
  };
  const Localiser::Options options;
  const auto [updates, probings, path_m] = place(options);
  // Beyond one probing per probe_every_m of travel: those the turning and new bests call for.
  constexpr int kOtherProbings = 5;
  EXPECT_LE(probings, path_m / options.probe_every_m + kOtherProbings) << "in " << updates << " updates";
  EXPECT_GE(probings, 3) << "a best carried 0.85 m is probed again on the way";
  Localiser::Options every_update;
  every_update.probe_every_m = 0.0;
  const auto [updates_before, probings_before, path_before_m] = place(every_update);
  EXPECT_GE(2 * probings_before, 3 * probings) << "in " << updates_before << " updates, " << path_before_m << " m";
}

// A plain rectangle looks the same turned half round: the localiser must say it cannot
// tell (not localised, ambiguous) rather than pick one of the two.
TEST(Localiser, StaysAmbiguousInASymmetricRoom) {
  sim::RoomScenario room;
  room.width_m = 8.0;
  room.height_m = 5.0;
  room.frames = 300;
  room.laser = sim::SickLmsLaser();
  const std::vector<SensorFrame> frames = sim::RoomFrames(room, "room", "first");
  StaticMap map{StaticMap::Options{}};
  for (const SensorFrame& f : frames) map.InsertScan(f.odometry, *f.scan);
  LocalisationRun run(map.grid(), 0.10, 2.0 * kDegree);
  const Pose2 unknown{12.0, -7.0, 2.0};  // the second session's odometry frame
  int localised = 0, ambiguous = 0;
  for (const SensorFrame& f : frames) {
    run.Step(unknown * f.odometry, *f.scan, std::nullopt);
    localised += run.localiser().estimate().localised;
    ambiguous += run.localiser().estimate().ambiguous;
  }
  EXPECT_EQ(localised, 0);
  EXPECT_GT(ambiguous, 200) << "of 300 updates";
}

// A 12 x 8 m hall that only a 10 cm post tells from its half-turned image: the post is a
// percent or so of the endpoints, so the mirror pose scores a little below the true one,
// update after update. That steady lead is evidence (a truly symmetric room leads by
// nothing, above); without counting it (lead_updates out of reach) the hall stayed
// ambiguous for all 400 updates of the robot's circling (with a 20 cm pillar, 65).
struct PostHall {
  PostHall() {
    room.width_m = 12.0;
    room.height_m = 8.0;
    room.frames = 400;
    world.walls = sim::MakeRoom(room);
    world.walls.AddRectangle({8.55, 5.25}, {8.65, 5.35});
    const sim::Scene scene(world, 0.0);
    std::mt19937_64 rng(7);
    for (const Pose2& pose : sim::RoomTrajectory(room)) {
      scans.push_back(sim::SimulateLaser(scene, pose, sim::LaserModel{}, rng, nullptr));
      truth.push_back(pose);
      map.InsertScan(pose, scans.back());
    }
  }
  sim::RoomScenario room;
  sim::World world;
  StaticMap map{StaticMap::Options{}};
  std::vector<LaserScan> scans;
  std::vector<Pose2> truth;
};

// The first update at which the second session is localised (-1: never), and how many
// localised updates were more than 0.5 m off.
std::pair<int, int> LocaliseInPostHall(const Localiser::Options& options) {
  static const PostHall* hall = new PostHall();
  DistanceField field{DistanceField::Options{}};
  field.Update(hall->map.grid());
  const FreeCells free(hall->map.grid());
  Localiser localiser(options);
  const Pose2 unknown{-20.0, 13.0, -2.5};
  int first = -1, wrong = 0;
  for (std::size_t i = 0; i < hall->scans.size(); ++i) {
    const Pose2 odom = unknown * hall->truth[i];
    const Localiser::Estimate e = localiser.Update(odom, hall->scans[i], field, free);
    if (!e.localised) continue;
    if (first < 0) first = static_cast<int>(i);
    wrong += ((e.map_from_odom * odom).translation() - hall->truth[i].translation()).norm() > 0.5;
  }
  return {first, wrong};
}

TEST(Localiser, APostsSteadyLeadTellsAHallFromItsMirror) {
  const auto [first, wrong] = LocaliseInPostHall(Localiser::Options{});
  std::cout << "hall with a post: localised at update " << first << " of 400, " << wrong << " updates wrong\n";
  ASSERT_GE(first, 0) << "never localised";
  EXPECT_LT(first, 120);
  EXPECT_EQ(wrong, 0);
  Localiser::Options ignoring_leads;
  ignoring_leads.lead_updates = 1000000;
  const auto [first_ignoring, wrong_ignoring] = LocaliseInPostHall(ignoring_leads);
  std::cout << "...counting no lead: localised at update " << first_ignoring << "\n";
  EXPECT_TRUE(first_ignoring < 0 || first_ignoring > first + 40) << first_ignoring;
}

// A robot that sends a scan every 1.5 m (the odd scans of aces-corrected.log, with
// odometry 3 % too long gaining 2 degrees of heading a metre, from an unknown start) in a
// building of long look-alike corridors: it must not be placed in the wrong corridor
// (before the probes it was, 16 to 20 m off in two seeds of five; before the turned
// probes, in one seed here, facing backwards in the right corridor), and it must be placed.
TEST(Localiser, ASparseRobotIsNotPlacedInALookAlikeCorridor) {
  absl::StatusOr<replay::CarmenLog> log = replay::ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/aces-corrected.log.gz");
  ASSERT_TRUE(log.ok()) << log.status();
  StaticMap map{StaticMap::Options{}};
  for (std::size_t i = 0; i < log->scans.size(); i += 2) map.InsertScan(log->scans[i].robot_pose, log->scans[i].scan);
  DistanceField field{DistanceField::Options{}};
  field.Update(map.grid());
  const FreeCells free(map.grid());
  sim::OdometryModel drifting;
  drifting.translation_noise = drifting.rotation_noise = 0.01;
  drifting.rotation_per_metre = 0.0;
  drifting.scale_error = 0.03;
  drifting.heading_bias_per_metre = 2.0 * kDegree;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    Localiser::Options options;
    options.seed = seed;
    Localiser localiser(options);
    const Pose2 unknown{-30.0 + 10.0 * seed, 25.0 - 8.0 * seed, 1.3 * seed};
    sim::Odometry odometry(drifting, unknown * log->scans[1].robot_pose, seed);
    int wrong = 0, scored = 0, placed = 0, frame = 0;
    for (std::size_t i = 1; i < log->scans.size(); i += 2, ++frame) {
      const Pose2 truth = log->scans[i].robot_pose;
      const Pose2 odom = i == 1 ? odometry.pose() : odometry.Step(log->scans[i - 2].robot_pose, truth);
      const Localiser::Estimate e = localiser.Update(odom, log->scans[i].scan, field, free, &map.grid());
      const double error = ((e.map_from_odom * odom).translation() - truth.translation()).norm();
      wrong += e.localised && error > 2.0;
      if (frame < 60) continue;
      ++scored;
      placed += e.localised && error <= 0.5;
    }
    std::cout << "aces, seed " << seed << ": " << placed << " of " << scored << " frames after the 60th placed within 0.5 m, "
              << wrong << " localised more than 2 m off\n";
    EXPECT_EQ(wrong, 0) << "seed " << seed;
    // Placed for 125, 157, 159, 155 and 156 of 160 frames (seed 1 first tries its true
    // place at frame 83: uniform draws seldom land in the right one of many corridors).
    EXPECT_GE(placed, 0.7 * scored) << "seed " << seed;
  }
}

// Carried elsewhere without the odometry knowing (a kidnap), the localiser must not stay
// confidently wrong: it reports the tracked pose with low confidence, gives it up, and
// finds the robot again.
TEST(Localiser, ReportsAKidnapAndRelocalises) {
  const HouseDays& house = TheHouse();
  LocalisationRun run(house.map.grid(), 0.10, 2.0 * kDegree);
  const std::size_t kidnap = 300, resume = 1100;
  ASSERT_GT(house.day_two.size(), resume + 600);
  for (std::size_t i = 0; i < kidnap; ++i) run.Step(house.day_two[i].frame.odometry, *house.day_two[i].frame.scan, std::nullopt);
  ASSERT_TRUE(run.localiser().estimate().localised);
  // From `resume` on, odometry goes on from where it was at the kidnap.
  const Pose2 odom_at_kidnap = house.day_two[kidnap - 1].frame.odometry;
  const Pose2 jump = odom_at_kidnap * house.day_two[resume].frame.odometry.Inverse();
  int confident_and_wrong = 0, lost = 0, right_at_end = 0;
  const double localised_score = Localiser::Options{}.localised_score;
  for (std::size_t i = resume; i < resume + 600; ++i) {
    const sim::SimFrame& f = house.day_two[i];
    const Pose2 odom = jump * f.frame.odometry;
    run.Step(odom, *f.frame.scan, std::nullopt);
    const Localiser::Estimate& e = run.localiser().estimate();
    const double error = ((e.map_from_odom * odom).translation() - f.truth.robot_pose.translation()).norm();
    confident_and_wrong += e.localised && e.score >= localised_score && error > 0.5;
    lost += !e.localised;
    if (i >= resume + 500) right_at_end += e.localised && error < 0.10;
  }
  std::cout << "kidnap: " << lost << " of 600 updates not localised, " << confident_and_wrong
            << " confident and wrong, " << right_at_end << " of the last 100 placed within 10 cm\n";
  EXPECT_GT(lost, 0) << "the kidnap went unnoticed";
  EXPECT_EQ(confident_and_wrong, 0);
  EXPECT_GE(right_at_end, 90);
}

// The session that defines the map, with odometry that drifts (2 degrees of heading per
// metre and 2 % noise): matching each scan to the map built so far keeps the robot, and
// so the map, far nearer the truth than the odometry alone (not at it: there is no loop
// closure, and a match must gain Options::mapping_min_gain to be taken). Five seeds.
TEST(Localiser, MappingSessionCorrectsTheOdometrysDrift) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    sim::ScenarioOptions options = sim::HouseDays(seed, 1);
    options.laser_rate_hz = 8.0;
    options.odometry = *sim::OdometryByName("bias");
    auto runner = *sim::ScenarioRunner::Create(options);
    StaticMap map{StaticMap::Options{}};
    DistanceField field{DistanceField::Options{}};
    Localiser localiser{Localiser::Options{}};
    double odometry_error = 0.0, mapping_error = 0.0, worst_mapping_error = 0.0;
    int frames = 0;
    while (std::optional<sim::SimFrame> f = runner->Next()) {
      field.Update(map.grid());
      const Localiser::Estimate e = localiser.UpdateMapping(f->frame.odometry, *f->frame.scan, field, &map.grid());
      const Pose2 placed = e.map_from_odom * f->frame.odometry;
      map.InsertScan(placed, *f->frame.scan);
      const Eigen::Vector2d truth = f->truth.robot_pose.translation();
      odometry_error += (f->frame.odometry.translation() - truth).norm();
      const double error = (placed.translation() - truth).norm();
      mapping_error += error;
      worst_mapping_error = std::max(worst_mapping_error, error);
      ++frames;
    }
    ASSERT_GT(frames, 500);
    odometry_error /= frames;
    mapping_error /= frames;
    std::cout << "seed " << seed << ": mean error " << odometry_error << " m by odometry, " << mapping_error
              << " m matched to the map being built (worst " << worst_mapping_error << " m)\n";
    EXPECT_LT(mapping_error, 0.5 * odometry_error) << "seed " << seed;
  }
}

TEST(VoxelThinned, KeepsOnePointPerSquare) {
  std::vector<Eigen::Vector2d> line;
  for (int k = 0; k < 100; ++k) line.emplace_back(0.005 + 0.01 * k, 0.05);  // 1 m, a point a centimetre
  const std::vector<Eigen::Vector2d> thinned = VoxelThinned(line, 0.1);
  ASSERT_EQ(thinned.size(), 10u);
  for (std::size_t k = 0; k < thinned.size(); ++k) EXPECT_NEAR(thinned[k].x(), 0.005 + 0.1 * k, 1e-9);
  EXPECT_EQ(VoxelThinned(line, 0.0).size(), line.size()) << "0: no thinning";
  EXPECT_EQ(VoxelThinned({{-0.05, -0.05}, {0.05, 0.05}}, 0.1).size(), 2u) << "squares on either side of 0";
}

}  // namespace
}  // namespace semap
