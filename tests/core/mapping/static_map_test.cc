// The static map of thesis 3.4.2 on the simulator's "days": objects moved between runs
// and a person walking must not stay in it; walls must.

#include "core/mapping/static_map.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/mapping/distance_field.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/shape.h"
#include "tests/support/scans.h"
#include "robot-agent/sim/truth_mapping.h"

namespace semap {
namespace {

// Days in the house at 8 scans a second (to keep the test quick), mapped from the
// true poses: the static-map rule on its own, "assuming the pose of the robot is known".
struct Days {
  Days() {
    runner = *sim::ScenarioRunner::Create(sim::HouseDays(7));
    sim::MapRunsFromTruth(*runner, static_cast<int>(runner->runs().size()), map);
  }
  std::unique_ptr<sim::ScenarioRunner> runner;
  StaticMap map{StaticMap::Options{}};
};

const Days& TheDays() {
  static const Days* days = new Days();
  return *days;
}

// The cells under an object's footprint at the laser's height, in the map (dock) frame.
std::vector<CellIndex> FootprintCells(const StaticMap& map, const sim::World& world, const sim::Placed& object) {
  std::vector<CellIndex> cells;
  const Pose2 map_from_object = world.dock.Inverse() * object.pose;
  const double r = map.grid().resolution();
  for (const sim::Band& band : object.type->bands) {
    if (band.z_min > 0.2 || band.z_max < 0.2) continue;
    for (const sim::Part& part : band.parts) {
      const double reach = part.Reach() + r;
      for (double y = -reach; y <= reach; y += r) {
        for (double x = -reach; x <= reach; x += r) {
          if (!sim::PartContains(part, {x, y})) continue;
          cells.push_back(map.grid().CellOf(map_from_object * Eigen::Vector2d(x, y)));
        }
      }
    }
  }
  return cells;
}

TEST(StaticMap, MovedObjectsLeaveItWhileWallsStay) {
  const Days& days = TheDays();
  const sim::World& world = days.runner->world();
  // Every place an object stood during the days and nothing stands on in the last run:
  // the cells under its footprint there.
  const auto& runs = days.runner->runs();
  std::set<std::pair<int32_t, int32_t>> under_last_run;
  for (const sim::Placed& o : runs.back().objects) {
    for (const CellIndex& c : FootprintCells(days.map, world, o)) under_last_run.insert({c.x, c.y});
  }
  std::set<std::pair<int32_t, int32_t>> vacated;
  for (std::size_t r = 0; r + 1 < runs.size(); ++r) {
    for (const sim::Placed& o : runs[r].objects) {
      for (const CellIndex& c : FootprintCells(days.map, world, o)) {
        if (!under_last_run.contains({c.x, c.y})) vacated.insert({c.x, c.y});
      }
    }
  }
  // Objects put against a wall overlap it; the cells of the wall slab and the cell beside
  // each face (which the static-map rule lets follow the wall, thesis 3.4.2) are the
  // wall's, not the object's.
  auto near_wall = [&](const Eigen::Vector2d& p) {
    for (const sim::SegmentWorld::Segment& s : world.wall_lines) {
      const Eigen::Vector2d d = s.b - s.a;
      const double t = std::clamp((p - s.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((s.a + t * d - p).norm() < world.wall_thickness / 2 + 0.1) return true;
    }
    return false;
  };
  int footprint = 0, footprint_occupied = 0;
  for (const auto& [x, y] : vacated) {
    if (near_wall(world.dock * days.map.grid().CellCentre({x, y}))) continue;
    ++footprint;
    footprint_occupied += days.map.State({x, y}) == CellState::kOccupied;
  }
  ASSERT_GT(footprint, 300);
  EXPECT_LT(footprint_occupied, 0.02 * footprint) << footprint_occupied << " of " << footprint;

  // Walls: along every wall's centre line, a sample is occupied when a cell across the
  // slab (its faces are 5 cm either side) is. Walls hidden behind furniture standing
  // against them are never seen and are left out.
  int wall = 0, wall_occupied = 0;
  const double res = days.map.grid().resolution();
  const Pose2 map_from_world = world.dock.Inverse();
  auto behind_furniture = [&](const Eigen::Vector2d& p) {
    for (const sim::Placed& f : world.furniture) {
      for (const sim::Band& band : f.type->bands) {
        for (const sim::Part& part : band.parts) {
          for (double dx : {-0.15, 0.0, 0.15}) {
            for (double dy : {-0.15, 0.0, 0.15}) {
              if (sim::PartContains(part, f.pose.Inverse() * Eigen::Vector2d(p + Eigen::Vector2d(dx, dy)))) return true;
            }
          }
        }
      }
    }
    return false;
  };
  for (const sim::SegmentWorld::Segment& s : world.wall_lines) {
    const Eigen::Vector2d along = (s.b - s.a).normalized(), across(-along.y(), along.x());
    const double length = (s.b - s.a).norm();
    for (double t = 0.15; t < length - 0.15; t += res) {
      const Eigen::Vector2d p = s.a + t * along;
      if (behind_furniture(p)) continue;
      ++wall;
      bool occupied = false;
      for (double side = -0.1; side <= 0.1; side += res / 2) {
        occupied = occupied || days.map.State(days.map.grid().CellOf(map_from_world * Eigen::Vector2d(p + side * across))) ==
                                   CellState::kOccupied;
      }
      wall_occupied += occupied;
    }
  }
  std::cout << "static map after 8 days: " << footprint_occupied << " of " << footprint
            << " vacated footprint cells occupied, " << wall_occupied << " of " << wall << " wall samples occupied\n";
  ASSERT_GT(wall, 500);
  EXPECT_GT(wall_occupied, 0.95 * wall) << wall_occupied << " of " << wall;
}

TEST(StaticMap, AWalkingPersonLeavesNoTrail) {
  const Days& days = TheDays();
  const sim::World& world = days.runner->world();
  const Pose2 map_from_world = world.dock.Inverse();
  // Cells within 0.15 m of the person's path (legs are 0.1 m either side of it).
  int path = 0, path_occupied = 0;
  const Eigen::Vector2d a = world.person_path.front(), b = world.person_path.back();
  const double res = days.map.grid().resolution();
  for (double t = 0.0; t <= 1.0; t += res / (b - a).norm()) {
    for (double off = -0.15; off <= 0.15; off += res) {
      const Eigen::Vector2d p = a + t * (b - a) + Eigen::Vector2d(0, off);
      ++path;
      path_occupied += days.map.State(days.map.grid().CellOf(map_from_world * p)) == CellState::kOccupied;
    }
  }
  std::cout << "person's path: " << path_occupied << " of " << path << " cells occupied\n";
  ASSERT_GT(path, 400);
  EXPECT_LT(path_occupied, 0.02 * path) << path_occupied << " of " << path;
}

TEST(StaticMap, ALockedFreeCellIgnoresReturnsUnlessBesideAWall) {
  StaticMap map{StaticMap::Options{}};
  LaserScan scan = testing::OneBeam(2.0f);
  const Pose2 robot{0.025, 0.025, 0.0};
  for (int i = 0; i < 10; ++i) map.InsertScan(robot, scan);  // cells 0..39 seen free 10 times
  ASSERT_TRUE(map.IsLockedFree({20, 0}));
  scan.ranges = {1.0f};  // something now stands at 1 m, on a locked cell
  for (int i = 0; i < 10; ++i) map.InsertScan(robot, scan);
  EXPECT_EQ(map.State({20, 0}), CellState::kFree);
  // The wall at 2 m: its cell is occupied, so a return in the locked cell beside it counts.
  EXPECT_EQ(map.State({40, 0}), CellState::kOccupied);
  scan.ranges = {1.96f};  // ends at x = 1.985, in cell 39
  for (int i = 0; i < 10; ++i) map.InsertScan(robot, scan);
  EXPECT_EQ(map.State({39, 0}), CellState::kOccupied);
}

TEST(StaticMap, RefusesScansThatWouldMakeTheMapSpanMoreThanItsSide) {
  StaticMap::Options options;
  options.max_side_m = 50.0;
  StaticMap map(options);
  map.InsertScan(Pose2{}, testing::OneBeam(5.0f));
  const std::size_t tiles = map.grid().TileCount();

  const absl::Status far = map.CheckExtent(Pose2{200000.0, 0.0, 0.0}, testing::OneBeam(5.0f), "odometry");
  EXPECT_EQ(far.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(far.message()), ::testing::HasSubstr("odometry puts the sensor at (200000, 0) m"));
  map.InsertScan(Pose2{200000.0, 0.0, 0.0}, testing::OneBeam(5.0f));
  EXPECT_EQ(map.grid().TileCount(), tiles);

  // The robot stands inside the limit; its beam reaches out of it.
  const absl::Status beam = map.CheckExtent(Pose2{10.0, 0.0, 0.0}, testing::OneBeam(60.0f, 80.0f), "odometry");
  EXPECT_EQ(beam.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(beam.message()), ::testing::HasSubstr("scan.ranges[0] (60 m) reaches (70, 0) m"));
  EXPECT_TRUE(map.CheckExtent(Pose2{10.0, 0.0, 0.0}, testing::OneBeam(30.0f), "odometry").ok());
  // One side at most: the limit holds along y too, and for a map that has grown to it.
  map.InsertScan(Pose2{0.0, 20.0, 0.0}, testing::OneBeam(5.0f));
  EXPECT_EQ(map.CheckExtent(Pose2{0.0, -40.0, 0.0}, testing::OneBeam(1.0f), "odometry").code(),
            absl::StatusCode::kOutOfRange);
}

TEST(StaticMap, BeamsBeyondTheMappingRangeReadAsNoReturn) {
  StaticMap::Options options;
  options.mapping_range_m = 10.0;
  StaticMap map(options);
  LaserScan scan = testing::OneBeam(999.0f, 1000.0f);
  scan.ranges.assign(5, 999.0f);  // a run of no returns: open space, cleared a little
  scan.angle_increment = 0.001f;
  for (int i = 0; i < 3; ++i) map.InsertScan(Pose2{}, scan);
  EXPECT_EQ(map.State(map.grid().CellOf({3.0, 0.0})), CellState::kFree);
  EXPECT_TRUE(std::isnan(map.grid().LogOdds(map.grid().CellOf({8.0, 0.0}))));  // beyond the 6 m clearing
  EXPECT_LE(map.grid().TileCount(), 4u);  // not the 300 tiles a 999 m beam crosses
}

TEST(StaticMap, ALocalisedSessionExtendsTheMapButNeverRewritesWhatItKnows) {
  StaticMap map{StaticMap::Options{}};
  const Pose2 robot{0.025, 0.025, 0.0};
  for (int i = 0; i < 5; ++i) map.InsertScan(robot, testing::OneBeam(2.0f));  // wall at 2 m
  ASSERT_EQ(map.State({40, 0}), CellState::kOccupied);
  // Placed 10 cm short, a localised session sees the wall at 2.1 m: it must not thicken
  // the wall into the cell behind it nor wear its face away.
  for (int i = 0; i < 20; ++i) map.InsertLocalisedScan(robot, testing::OneBeam(2.1f));
  EXPECT_EQ(map.State({40, 0}), CellState::kOccupied);
  const float behind = map.grid().LogOdds({42, 0});
  EXPECT_TRUE(std::isnan(behind) || behind > 0.0f) << "a cell not known may be extended, never cleared";
  // A chair taken away: known cells stay as the defining session saw them...
  StaticMap room{StaticMap::Options{}};
  for (int i = 0; i < 5; ++i) room.InsertScan(robot, testing::OneBeam(1.0f));
  ASSERT_EQ(room.State({20, 0}), CellState::kOccupied);
  for (int i = 0; i < 5; ++i) room.InsertLocalisedScan(robot, testing::OneBeam(3.0f));
  EXPECT_EQ(room.State({20, 0}), CellState::kOccupied);
  // ...while ground not known before, beyond it, is mapped.
  EXPECT_EQ(room.State({60, 0}), CellState::kOccupied);
  EXPECT_EQ(room.State({40, 0}), CellState::kFree);
}

// A localised scan that sees only what the map knows changes no cell, and marks no tile as
// changed: the store would write it again for nothing.
TEST(StaticMap, ALocalisedScanOfWhatItKnowsMarksNoTileChanged) {
  StaticMap map{StaticMap::Options{}};
  const Pose2 robot{0.025, 0.025, 0.0};
  for (int i = 0; i < 5; ++i) map.InsertScan(robot, testing::OneBeam(2.0f));  // wall at 2 m, all known up to it
  map.mutable_grid().ClearDirtyTiles();
  const OccupancyGrid::TileCells before = *map.grid().FindTile({0, 0});
  map.InsertLocalisedScan(robot, testing::OneBeam(2.0f));
  EXPECT_EQ(map.grid().scans_inserted(), 6u);
  EXPECT_TRUE(map.grid().DirtyTiles().empty());
  const OccupancyGrid::TileCells& after = *map.grid().FindTile({0, 0});
  for (int i = 0; i < OccupancyGrid::kTileCells; ++i) {
    ASSERT_TRUE(before[i] == after[i] || (std::isnan(before[i]) && std::isnan(after[i]))) << i;
  }
  // One that reaches new ground marks its tile.
  map.InsertLocalisedScan(robot, testing::OneBeam(2.5f));
  EXPECT_FALSE(map.grid().DirtyTiles().empty());
}

}  // namespace
}  // namespace semap
