// Looking again (core/memory/look_suggestions.h): the objects whose identity is least
// settled, each with a route round it through the map's known free space, over the sides
// it has not been seen from, chained from where the robot stands.

#include "core/memory/look_suggestions.h"

#include <numbers>

#include <gtest/gtest.h>

#include "core/memory/object_learning.h"
#include "tests/support/scanned_world.h"

namespace semap {
namespace {

// An empty room of 8 x 6 m, scanned from inside.
OccupancyGrid Room() {
  sim::SegmentWorld world;
  world.AddRectangle({0, 0}, {8, 6});
  return testing::ScannedWorld(world, {{2, 2}, {6, 2}, {2, 4}, {6, 4}});
}

GraphOfViews Words(int from, int to) {
  GraphOfViews g;
  for (int i = from; i < to; ++i) g.AddNode({DescriptorType::kTld, i});
  return g;
}

GraphOfViews Join(const GraphOfViews& a, const GraphOfViews& b) { return Union(a, b); }

// Learns an observation of `words` seen at `at` from the sides in `seen_from`.
ObjectId Learn(ObjectLearning& learning, const GraphOfViews& words, Eigen::Vector2d at, double now,
               ViewSectors seen_from, bool moving = false) {
  Observation o;
  o.graph = words;
  o.length = static_cast<double>(words.size());
  ObjectMemory::Where where;
  where.known = true;
  where.position = at;
  where.now = now;
  where.session_id = "s";
  where.seen_from = seen_from;
  where.moving = moving;
  return learning.Learn(o, where).object.object;
}

constexpr ViewSectors kOneSide = 1;  // sector 0: seen from the east only

// The share of sides round `centre` the route's poses were at, beyond 0.5 m.
ViewSectors SidesOfRoute(const std::vector<Pose2>& route, const Eigen::Vector2d& centre) {
  std::vector<Eigen::Vector2d> points;
  for (const Pose2& p : route) {
    if ((p.translation() - centre).norm() < 1.6) points.push_back(p.translation());  // round it, not on the way
  }
  return SectorsSeenFrom(centre, points, 0.5);
}

TEST(LookSuggestions, AThingSeenFromOneSideGetsARouteRoundTheOthersThroughFreeSpace) {
  const OccupancyGrid grid = Room();
  ObjectLearning learning({});
  const Eigen::Vector2d thing(4, 3);
  const ObjectId o = Learn(learning, Words(0, 20), thing, 10, kOneSide);
  const LookOptions options;
  const absl::StatusOr<std::vector<LookSuggestion>> looks =
      SuggestLooks(learning.objects(), grid, {1, 1, 0}, 5, options);
  ASSERT_TRUE(looks.ok()) << looks.status();
  ASSERT_EQ(looks->size(), 1u);
  const LookSuggestion& look = looks->front();
  EXPECT_EQ(look.object, o);
  ASSERT_EQ(look.reasons.size(), 1u);
  EXPECT_EQ(look.reasons[0], LookReason::kPartlySeen);
  EXPECT_EQ(look.seen_from, kOneSide);
  EXPECT_NE(look.why.find("seen from 1 of 12 sides"), std::string::npos) << look.why;
  ASSERT_GE(look.route.size(), 3u);
  EXPECT_NEAR(look.route.front().x, 1, 0.06);
  EXPECT_NEAR(look.route.front().y, 1, 0.06);
  // The room is open all round it: the route goes round every side not yet seen.
  EXPECT_EQ(SidesOfRoute(look.route, thing) | kOneSide, kAllViewSectors);
  const absl::StatusOr<FreeSpace> space = FreeSpace::Of(grid, options.free_space);
  ASSERT_TRUE(space.ok());
  double length = 0;
  for (std::size_t i = 1; i < look.route.size(); ++i) {
    const Eigen::Vector2d a = look.route[i - 1].translation(), b = look.route[i].translation();
    EXPECT_TRUE(space->Clear(a, b)) << "leg " << i << " keeps clear of the walls";
    length += (b - a).norm();
    EXPECT_GE((b - thing).norm(), options.object_clearance_m) << "never into the thing itself";
    const Eigen::Vector2d heading(std::cos(look.route[i - 1].theta), std::sin(look.route[i - 1].theta));
    if ((b - a).norm() > 1e-6) {
      EXPECT_NEAR(heading.dot((b - a).normalized()), 1.0, 1e-6) << "each pose heads to the next";
    }
  }
  EXPECT_NEAR(look.approach_m + look.look_m, length, 1e-6);
  EXPECT_GT(look.look_m, 5.0) << "most of a circle of about 1.2 m";
}

TEST(LookSuggestions, AThingAgainstAWallIsLookedAtRoundItsOpenSideOnceWithoutTurningBack) {
  ObjectLearning learning({});
  const Eigen::Vector2d thing(4, 1.0);  // 1 m from the room's south wall
  Learn(learning, Words(0, 20), thing, 10, 0);
  const absl::StatusOr<std::vector<LookSuggestion>> looks = SuggestLooks(learning.objects(), Room(), {4, 5, 0}, 5, {});
  ASSERT_TRUE(looks.ok()) << looks.status();
  ASSERT_EQ(looks->size(), 1u);
  const LookSuggestion& look = looks->front();
  std::vector<double> bearings;
  for (const Pose2& p : look.route) {
    const Eigen::Vector2d d = p.translation() - thing;
    if (d.norm() < 1.6) bearings.push_back(std::atan2(d.y(), d.x()));
  }
  ASSERT_GE(bearings.size(), 6u);
  double turned = 0;
  int sign = 0;
  for (std::size_t i = 1; i < bearings.size(); ++i) {
    const double step = NormaliseAngle(bearings[i] - bearings[i - 1]);
    if (std::abs(step) < 1e-9) continue;
    const int s = step > 0 ? 1 : -1;
    if (sign == 0) sign = s;
    EXPECT_EQ(s, sign) << "round it one way, never back over what it saw (step " << i << ")";
    turned += std::abs(step);
  }
  EXPECT_GT(turned, 2.0) << "most of the open half";
  // Within 0.45 m of the wall nothing is driven: the four sides facing it (225 to 315
  // degrees at 0.9 to 1.5 m) are left, 120 degrees of the circle.
  EXPECT_LT(turned, 4 * std::numbers::pi / 3 + 0.1) << "the wall's side cannot be driven";
}

TEST(LookSuggestions, AThingSeenFromEverySideAndLikeNothingElseIsSettled) {
  ObjectLearning learning({});
  Learn(learning, Words(0, 20), {4, 3}, 10, kAllViewSectors);
  const absl::StatusOr<std::vector<LookSuggestion>> looks = SuggestLooks(learning.objects(), Room(), {1, 1, 0}, 5, {});
  ASSERT_TRUE(looks.ok());
  EXPECT_TRUE(looks->empty());
}

TEST(LookSuggestions, ThingsThatMoveOnTheirOwnAreNotLookedAt) {
  ObjectLearning learning({});
  Learn(learning, Words(0, 20), {4, 3}, 10, kOneSide, /*moving=*/true);
  const absl::StatusOr<std::vector<LookSuggestion>> looks = SuggestLooks(learning.objects(), Room(), {1, 1, 0}, 5, {});
  ASSERT_TRUE(looks.ok());
  EXPECT_TRUE(looks->empty());
}

TEST(LookSuggestions, WhatAppearedAfterAThingWasSeenGoneIsLookedAtBeforeWhatIsNearer) {
  const OccupancyGrid grid = Room();
  ObjectLearning learning({});
  const ObjectId chair = Learn(learning, Words(0, 20), {6.5, 4.5}, 10, kAllViewSectors);
  const ObjectId near = Learn(learning, Words(100, 120), {2, 2}, 11, kOneSide);
  for (int i = 0; i < ObjectMemory::Options{}.absence.scans_to_miss; ++i) {
    learning.mutable_objects().LookedAtPlace(chair, PlaceLook::kSeenThrough, 20);
  }
  ASSERT_TRUE(learning.objects().Missing(chair));
  // Its other side: a few of its words, too few to be taken for it.
  const ObjectId appeared = Learn(learning, Join(Words(15, 20), Words(200, 215)), {6, 1.5}, 30, kOneSide);
  ASSERT_NE(appeared, chair);
  const absl::StatusOr<std::vector<LookSuggestion>> looks = SuggestLooks(learning.objects(), grid, {1, 1, 0}, 5, {});
  ASSERT_TRUE(looks.ok()) << looks.status();
  ASSERT_EQ(looks->size(), 2u);
  EXPECT_EQ((*looks)[0].object, appeared);
  EXPECT_EQ((*looks)[0].reasons.front(), LookReason::kMayBeGoneThing);
  EXPECT_EQ((*looks)[0].related, chair);
  EXPECT_GT((*looks)[0].related_likeness, 0.0);
  EXPECT_NE((*looks)[0].why.find("after object " + std::to_string(chair) + " was seen gone"), std::string::npos);
  EXPECT_EQ((*looks)[1].object, near);
  // Chained: the second starts where the first ended.
  EXPECT_LT(((*looks)[1].route.front().translation() - (*looks)[0].route.back().translation()).norm(), 0.06);
  const absl::StatusOr<std::vector<LookSuggestion>> one = SuggestLooks(learning.objects(), grid, {1, 1, 0}, 1, {});
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u) << "at most as many as asked";
}

TEST(LookSuggestions, AnObjectAsAlikeAsOneThingSeenTwiceIsLookedAt) {
  ObjectLearning learning({});
  const ObjectId a = Learn(learning, Words(0, 20), {2, 4}, 10, kAllViewSectors);
  const ObjectId b = Learn(learning, Join(Words(0, 8), Words(300, 312)), {6, 2}, 20, kAllViewSectors);
  ASSERT_NE(a, b);
  const absl::StatusOr<std::vector<LookSuggestion>> looks = SuggestLooks(learning.objects(), Room(), {1, 1, 0}, 5, {});
  ASSERT_TRUE(looks.ok());
  ASSERT_FALSE(looks->empty());
  for (const LookSuggestion& look : *looks) {
    EXPECT_EQ(look.reasons.front(), LookReason::kAlikeAnother);
    EXPECT_EQ(look.related, look.object == a ? b : a);
    EXPECT_GE(look.related_likeness, LookOptions{}.alike_likeness);
    EXPECT_GT(look.look_m, 5.0) << "seen from every side: the look goes all round again";
  }
}

TEST(LookSuggestions, AThingBeyondTheRobotsReachWaitsForAnotherTime) {
  ObjectLearning learning({});
  Learn(learning, Words(0, 20), {6.5, 4.5}, 10, kOneSide);
  LookOptions near;
  near.reach_m = 4.0;  // the thing's circle would leave the 4 m square round the robot
  const absl::StatusOr<std::vector<LookSuggestion>> looks = SuggestLooks(learning.objects(), Room(), {1, 1, 0}, 5, near);
  ASSERT_TRUE(looks.ok()) << looks.status();
  EXPECT_TRUE(looks->empty());
  const absl::StatusOr<std::vector<LookSuggestion>> wider = SuggestLooks(learning.objects(), Room(), {1, 1, 0}, 5, {});
  ASSERT_TRUE(wider.ok());
  EXPECT_EQ(wider->size(), 1u);
}

TEST(LookSuggestions, ARobotOffTheMapOrAnEmptyMapGetsAClearRefusal) {
  ObjectLearning learning({});
  Learn(learning, Words(0, 20), {4, 3}, 10, kOneSide);
  const absl::StatusOr<std::vector<LookSuggestion>> off = SuggestLooks(learning.objects(), Room(), {30, 30, 0}, 5, {});
  EXPECT_EQ(off.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(off.status().message().find("(30.00, 30.00)"), std::string::npos) << off.status();
  const OccupancyGrid empty(OccupancyGrid::Options{});
  EXPECT_EQ(SuggestLooks(learning.objects(), empty, {1, 1, 0}, 5, {}).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace semap
