// Where a robot may drive (core/mapping/free_space.h): the static map's known free cells,
// kept the robot's clearance from what it holds occupied, and the shortest routes over
// them, which go round walls and never into what the map has not seen.

#include "core/mapping/free_space.h"

#include <gtest/gtest.h>

#include "tests/support/scanned_world.h"

namespace semap {
namespace {

using testing::ScannedWorld;

// Two rooms of 4 x 4 m side by side, a wall between them from the floor to `wall_top`
// (4: closed; less: a gap above it).
OccupancyGrid TwoRooms(double wall_top) {
  sim::SegmentWorld world;
  world.AddRectangle({0, 0}, {8, 4});
  world.AddSegment({4, 0}, {4, wall_top});
  return ScannedWorld(world, {{2, 1}, {2, 3}, {6, 1}, {6, 3}, {4, 3.6}});
}

double Length(const std::vector<Eigen::Vector2d>& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

TEST(FreeSpace, AnEmptyMapHasNowhereToDrive) {
  const OccupancyGrid grid(OccupancyGrid::Options{});
  const absl::StatusOr<FreeSpace> space = FreeSpace::Of(grid, {});
  EXPECT_EQ(space.status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(FreeSpace, AMapLargerThanTheBoundIsRefusedBeforeAnythingIsAllocated) {
  FreeSpace::Options small;
  small.max_cells = 1000;
  const absl::StatusOr<FreeSpace> space = FreeSpace::Of(TwoRooms(3.0), small);
  EXPECT_EQ(space.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(space.status().message().find("at most 1000"), std::string::npos) << space.status();
}

TEST(FreeSpace, AWindowPlansOverTheSurroundingsOnly) {
  const absl::StatusOr<FreeSpace> space = FreeSpace::Of(TwoRooms(3.0), {}, FreeSpace::Window{{2, 2}, 1.5});
  ASSERT_TRUE(space.ok()) << space.status();
  EXPECT_TRUE(space->Passable({2, 2}));
  EXPECT_FALSE(space->Passable({6, 2})) << "outside the window";
  // The middle wall (x = 4) lies outside a window that ends at x = 3.7: it still keeps
  // the robot its clearance away inside.
  const absl::StatusOr<FreeSpace> beside = FreeSpace::Of(TwoRooms(3.0), {}, FreeSpace::Window{{2.2, 2}, 1.5});
  ASSERT_TRUE(beside.ok());
  EXPECT_TRUE(beside->Passable({3.0, 2}));
  EXPECT_FALSE(beside->Passable({3.65, 2})) << "0.35 m from a wall outside the window";
  EXPECT_EQ(FreeSpace::Of(TwoRooms(3.0), {}, FreeSpace::Window{{50, 50}, 1.0}).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

TEST(FreeSpace, TheRoomIsPassableButNotWithinTheClearanceOfAWallNorOutside) {
  const absl::StatusOr<FreeSpace> space = FreeSpace::Of(TwoRooms(3.0), {});
  ASSERT_TRUE(space.ok()) << space.status();
  EXPECT_TRUE(space->Passable({2, 2}));
  EXPECT_TRUE(space->Passable({2, 0.6}));    // 0.6 m from the wall, clearance 0.45
  EXPECT_FALSE(space->Passable({2, 0.3}));   // inside the clearance
  EXPECT_FALSE(space->Passable({3.85, 1}));  // beside the middle wall
  EXPECT_FALSE(space->Passable({2, -1}));    // beyond the walls: never seen
  EXPECT_FALSE(space->Passable({100, 100}));
  EXPECT_FALSE(space->Clear({2, 2}, {6, 2})) << "through the middle wall";
  EXPECT_TRUE(space->Clear({1, 2}, {3, 2}));
}

TEST(FreeSpace, ARouteGoesRoundAWallThroughTheGapAndStaysClear) {
  const absl::StatusOr<FreeSpace> space = FreeSpace::Of(TwoRooms(3.0), {});
  ASSERT_TRUE(space.ok());
  const FreeSpace::Reach reach = space->From({2, 1});
  ASSERT_TRUE(reach.Reaches({6, 1}));
  const std::vector<Eigen::Vector2d> path = reach.PathTo({6, 1});
  ASSERT_GE(path.size(), 3u) << "a straight line would cross the wall";
  EXPECT_EQ(path.front(), Eigen::Vector2d(2, 1));
  EXPECT_EQ(path.back(), Eigen::Vector2d(6, 1));
  bool through_gap = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_TRUE(space->Clear(path[i - 1], path[i])) << "leg " << i;
    through_gap |= path[i].y() > 3.0;
  }
  EXPECT_TRUE(through_gap);
  // Up to the gap and down again: about 2.4 m up, 4 m across, 2.4 m down.
  EXPECT_GT(Length(path), 6.0);
  EXPECT_LT(Length(path), 10.0);
  EXPECT_NEAR(reach.DistanceTo({6, 1}), Length(path), 0.6) << "the legs straighten the cell path";
  EXPECT_LE(path.size(), 8u) << "cut to straight legs";
}

TEST(FreeSpace, NothingBeyondAClosedWallIsReached) {
  const absl::StatusOr<FreeSpace> space = FreeSpace::Of(TwoRooms(4.0), {});
  ASSERT_TRUE(space.ok());
  const FreeSpace::Reach reach = space->From({2, 1});
  EXPECT_TRUE(reach.Reaches({2, 3}));
  EXPECT_FALSE(reach.Reaches({6, 1}));
  EXPECT_TRUE(reach.PathTo({6, 1}).empty());
  EXPECT_FALSE(space->From({3.9, 2}).Reaches({2, 2})) << "a start inside the clearance reaches nothing";
}

TEST(FreeSpace, AClosedDiscIsKeptClearOfAndTheNearestPassableCellIsFound) {
  absl::StatusOr<FreeSpace> space = FreeSpace::Of(TwoRooms(3.0), {});
  ASSERT_TRUE(space.ok());
  space->Close({2, 2}, 0.6);
  EXPECT_FALSE(space->Passable({2, 2}));
  EXPECT_FALSE(space->Passable({2.5, 2}));
  EXPECT_TRUE(space->Passable({2.7, 2}));
  const std::optional<Eigen::Vector2d> near = space->NearestPassable({2.3, 2}, 1.0);
  ASSERT_TRUE(near.has_value());
  EXPECT_TRUE(space->Passable(*near));
  EXPECT_NEAR((*near - Eigen::Vector2d(2.3, 2)).norm(), 0.3, 0.06);
  EXPECT_FALSE(space->NearestPassable({2, 2}, 0.3).has_value()) << "nothing within 0.3 m of the middle";
  const std::vector<Eigen::Vector2d> round = space->From({1, 2}).PathTo({3, 2});
  ASSERT_FALSE(round.empty());
  for (std::size_t i = 1; i < round.size(); ++i) EXPECT_TRUE(space->Clear(round[i - 1], round[i]));
}

}  // namespace
}  // namespace semap
