// Telling a thing that moves on its own (the walking person) from one that stands still,
// on the laser alone: tracks of the house's last day, and views made by hand.

#include "core/perception/own_motion.h"

#include <cmath>
#include <iostream>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "core/mapping/occupancy_grid.h"
#include "core/mapping/static_map.h"
#include "core/perception/novelty_detector.h"
#include "robot-agent/sim/truth_mapping.h"
#include "tests/support/sim_detections.h"

namespace semap {
namespace {

// Every ended track of the last day of the house (objects moved since the map was made,
// a person walking), with the truth id most of its detections came from.
struct LastDayTracks {
  LastDayTracks() {
    auto runner = *sim::ScenarioRunner::Create(sim::HouseDays(11));
    const std::vector<sim::SimFrame> frames =
        sim::MapRunsFromTruth(*runner, static_cast<int>(runner->runs().size()) - 1, map);
    field.Update(map.grid());
    const NoveltyDetector detector(NoveltyDetector::Options{});
    Tracker tracker(Tracker::Options{});
    std::map<uint64_t, std::map<int32_t, int>> votes;  // track id -> truth id -> detections
    uint64_t sequence = 0;
    for (const sim::SimFrame& f : frames) {
      for (const sim::ObjectTruth& o : f.truth.objects) {
        if (o.type == "person") person = o.id;
      }
      const auto [detections, truth] = testing::DetectWithTruth(detector, field, f);
      Tracker::Update update = tracker.Process(detections, f.truth.robot_pose, f.frame.timestamp, ++sequence);
      for (std::size_t i = 0; i < truth.size(); ++i) ++votes[update.assigned[i]][truth[i]];
      for (Track& t : update.ended) Keep(std::move(t), votes);
    }
    for (Track& t : tracker.EndAll()) Keep(std::move(t), votes);
  }

  void Keep(Track track, const std::map<uint64_t, std::map<int32_t, int>>& votes) {
    int most = 0;
    int32_t of = sim::kNoHit;
    for (const auto& [id, n] : votes.at(track.id)) {
      if (n > most) of = id, most = n;
    }
    tracks.push_back({of, std::move(track)});
  }

  StaticMap map{StaticMap::Options{}};
  DistanceField field{DistanceField::Options{}};
  int32_t person = sim::kNoHit;
  std::vector<std::pair<int32_t, Track>> tracks;
};

const LastDayTracks& TheLastDay() {
  static const LastDayTracks* day = new LastDayTracks();
  return *day;
}

// The learner keeps a track of 5 views or more (TrackModeller): shorter ones never become
// objects, so they are not counted here.
constexpr std::size_t kLearnedViews = 5;

TEST(OwnMotion, TheWalkingPersonsTracksMoveOnTheirOwnAndThingsStandingStillDoNot) {
  const LastDayTracks& day = TheLastDay();
  ASSERT_NE(day.person, sim::kNoHit);
  int person = 0, person_moving = 0, person_travelled = 0, still = 0, still_moving = 0;
  for (const auto& [truth, track] : day.tracks) {
    if (track.views.size() < kLearnedViews || truth == sim::kNoHit || truth == sim::kStaticStructure) continue;
    const bool moving = MovesOnItsOwn(track, day.field, OwnMotionOptions{});
    if (truth == day.person) {
      ++person;
      person_moving += moving;
      person_travelled += TrackTravel(track) > OwnMotionOptions{}.travel_m;
    } else {
      ++still;
      still_moving += moving;
    }
  }
  std::cout << "own motion on the last day: " << person_moving << " of " << person
            << " tracks of the person (travel alone: " << person_travelled << "), " << still_moving << " of "
            << still << " tracks of things standing still\n";
  ASSERT_GE(person, 10);
  ASSERT_GE(still, 20);
  EXPECT_GE(person_moving, 0.75 * person);
  EXPECT_GT(person_moving, person_travelled);  // the surfaces find walks too short to wander
  EXPECT_LE(still_moving, 0.05 * still);
}

// A disc of radius 6 cm round c: the points of its near half seen from below.
std::vector<Eigen::Vector2d> Leg(const Eigen::Vector2d& c) {
  std::vector<Eigen::Vector2d> points;
  for (double a = -std::numbers::pi; a <= 0; a += 0.2) points.push_back(c + 0.06 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  return points;
}

TrackView At(double time, std::vector<Eigen::Vector2d> points) {
  TrackView view;
  view.time = time;
  for (const Eigen::Vector2d& p : points) view.detection.centroid += p / static_cast<double>(points.size());
  view.detection.points = std::move(points);
  return view;
}

// No map: nothing is wall.
DistanceField EmptyField() {
  DistanceField field{DistanceField::Options{}};
  field.Update(OccupancyGrid(OccupancyGrid::Options{}));
  return field;
}

TEST(OwnMotion, AShortWalkTooShortToWanderStillMovesOnItsOwn) {
  Track walk;
  for (int k = 0; k < 12; ++k) {  // 1.5 s at 0.6 m/s: 0.9 m, legs swinging
    const double t = k / 8.0;
    const double swing = 0.2 * std::sin(2 * std::numbers::pi * 0.9 * t);
    std::vector<Eigen::Vector2d> legs = Leg({0.6 * t + swing, 2.1});
    for (const Eigen::Vector2d& p : Leg({0.6 * t - swing, 1.9})) legs.push_back(p);
    walk.views.push_back(At(t, std::move(legs)));
  }
  const DistanceField field = EmptyField();
  ASSERT_LT(TrackTravel(walk), OwnMotionOptions{}.travel_m);
  ASSERT_TRUE(StillShare(walk, field, OwnMotionOptions{}).has_value());
  EXPECT_LT(*StillShare(walk, field, OwnMotionOptions{}), 0.1);
  EXPECT_TRUE(MovesOnItsOwn(walk, field, OwnMotionOptions{}));
}

TEST(OwnMotion, AThingSeenFaceAfterFaceFromAPassingRobotStandsStill) {
  // A 0.6 m square table leg by leg: each view shows what the robot sees as it passes,
  // the near legs first, then the far ones coming into view beside them.
  const std::vector<Eigen::Vector2d> legs = {{0, 2}, {0.6, 2}, {0, 2.6}, {0.6, 2.6}};
  Track table;
  for (int k = 0; k < 24; ++k) {  // 3 s
    std::vector<Eigen::Vector2d> seen;
    for (std::size_t i = 0; i < legs.size(); ++i) {
      if (i < 2 || k >= 8) {
        for (const Eigen::Vector2d& p : Leg(legs[i])) seen.push_back(p);
      }
    }
    table.views.push_back(At(k / 8.0, std::move(seen)));
  }
  const DistanceField field = EmptyField();
  EXPECT_GT(*StillShare(table, field, OwnMotionOptions{}), 0.5);
  EXPECT_FALSE(MovesOnItsOwn(table, field, OwnMotionOptions{}));
}

TEST(OwnMotion, AGlimpseShorterThanTheLagIsNotJudged) {
  Track glimpse;
  for (int k = 0; k < 6; ++k) glimpse.views.push_back(At(k / 8.0, Leg({0.3 * k, 2})));
  EXPECT_FALSE(StillShare(glimpse, EmptyField(), OwnMotionOptions{}).has_value());
  EXPECT_FALSE(MovesOnItsOwn(glimpse, EmptyField(), OwnMotionOptions{}));
}

}  // namespace
}  // namespace semap
