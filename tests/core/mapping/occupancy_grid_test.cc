#include "core/mapping/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "robot-agent/sim/room_scenario.h"
#include "tests/support/scans.h"

namespace semap {
namespace {

using testing::OneBeam;

struct RoomCounts {
  int interior = 0, interior_free = 0;
  int outside = 0, outside_unobserved = 0;
  int wall_samples = 0, wall_occupied = 0;
};

// Scores a grid against the known 6 x 4 m room: cells well inside should be free, cells
// outside never observed, and the walls occupied along their whole length.
RoomCounts ScoreRoom(const OccupancyGrid& grid, double width, double height) {
  RoomCounts counts;
  const double r = grid.resolution();
  for (int32_t y = static_cast<int32_t>(-1.0 / r); y < static_cast<int32_t>((height + 1.0) / r); ++y) {
    for (int32_t x = static_cast<int32_t>(-1.0 / r); x < static_cast<int32_t>((width + 1.0) / r); ++x) {
      const Eigen::Vector2d c = grid.CellCentre({x, y});
      const bool inside = c.x() > 0 && c.x() < width && c.y() > 0 && c.y() < height;
      const double to_wall = std::min({std::abs(c.x()), std::abs(width - c.x()), std::abs(c.y()),
                                       std::abs(height - c.y())});
      if (inside && to_wall > 0.15) {
        ++counts.interior;
        counts.interior_free += grid.State({x, y}) == CellState::kFree;
      } else if (!inside && (c.x() < -0.1 || c.x() > width + 0.1 || c.y() < -0.1 || c.y() > height + 0.1)) {
        ++counts.outside;
        counts.outside_unobserved += std::isnan(grid.LogOdds({x, y}));
      }
    }
  }
  // A wall lies on a cell boundary; its returns land in the cells on either side.
  auto occupied_near = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& across) {
    return grid.State(grid.CellOf(p + 0.5 * r * across)) == CellState::kOccupied ||
           grid.State(grid.CellOf(p - 0.5 * r * across)) == CellState::kOccupied;
  };
  for (double s = 0.1; s < width - 0.1; s += r) {
    for (double wy : {0.0, height}) {
      ++counts.wall_samples;
      counts.wall_occupied += occupied_near({s, wy}, {0, 1});
    }
  }
  for (double s = 0.1; s < height - 0.1; s += r) {
    for (double wx : {0.0, width}) {
      ++counts.wall_samples;
      counts.wall_occupied += occupied_near({wx, s}, {1, 0});
    }
  }
  return counts;
}

TEST(OccupancyGrid, AKnownRoomScannedFromKnownPosesHasWallsFreeInsideUnknownOutside) {
  sim::RoomScenario room;  // 6 x 4 m, 12 poses, Hokuyo-like laser with 1 cm noise
  OccupancyGrid grid(OccupancyGrid::Options{});
  for (const SensorFrame& frame : sim::RoomFrames(room, "lab", "s")) grid.InsertScan(frame.odometry, *frame.scan);

  const RoomCounts counts = ScoreRoom(grid, room.width_m, room.height_m);
  ASSERT_GT(counts.interior, 8000);
  EXPECT_GE(counts.interior_free, 0.99 * counts.interior) << counts.interior_free << " / " << counts.interior;
  EXPECT_EQ(counts.outside_unobserved, counts.outside);
  EXPECT_GE(counts.wall_occupied, 0.97 * counts.wall_samples)
      << counts.wall_occupied << " / " << counts.wall_samples;
  // The observed extent is the room plus the wall cells on its outside edge.
  const std::optional<CellBounds> bounds = grid.ObservedBounds();
  ASSERT_TRUE(bounds.has_value());
  EXPECT_NEAR(bounds->width() * grid.resolution(), room.width_m, 0.16);
  EXPECT_NEAR(bounds->height() * grid.resolution(), room.height_m, 0.16);
}

TEST(OccupancyGrid, ABeamFreesTheCellsItCrossesAndOccupiesItsReturn) {
  OccupancyGrid grid(OccupancyGrid::Options{});
  const Pose2 robot{0.025, 0.025, 0.0};  // centre of cell (0, 0)
  grid.InsertScan(robot, OneBeam(1.0f));  // the return is in cell (20, 0)
  for (int x = 0; x < 20; ++x) {
    EXPECT_NEAR(grid.LogOdds({x, 0}), grid.options().log_odds_miss, 1e-6) << "cell " << x;
  }
  EXPECT_NEAR(grid.LogOdds({20, 0}), grid.options().log_odds_hit, 1e-6);
  EXPECT_EQ(grid.State({20, 0}), CellState::kOccupied);
  EXPECT_TRUE(std::isnan(grid.LogOdds({21, 0})));
  EXPECT_TRUE(std::isnan(grid.LogOdds({5, 1})));
  // One miss leaves a cell undecided; a second makes it free.
  EXPECT_EQ(grid.State({5, 0}), CellState::kUnknown);
  grid.InsertScan(robot, OneBeam(1.0f));
  EXPECT_EQ(grid.State({5, 0}), CellState::kFree);
}

TEST(OccupancyGrid, UpdatesEachCellAtMostOncePerScanAndReturnsWin) {
  OccupancyGrid grid(OccupancyGrid::Options{});
  LaserScan scan = OneBeam(1.0f);
  // Three beams almost together: one returns at 0.5 m, two pass through that cell.
  scan.angle_increment = 1e-4f;
  scan.ranges = {2.0f, 0.5f, 2.0f};
  grid.InsertScan({0.025, 0.025, 0.0}, scan);
  EXPECT_NEAR(grid.LogOdds({10, 0}), grid.options().log_odds_hit, 1e-6);
  EXPECT_NEAR(grid.LogOdds({5, 0}), grid.options().log_odds_miss, 1e-6);
}

TEST(OccupancyGrid, NoReturnBeamsClearOnlyUpToTheirLimitAndShortReadingsAreIgnored) {
  OccupancyGrid::Options options;
  options.no_return_clear_range_m = 1.0;
  OccupancyGrid grid(options);
  // Seven beams 0.001 rad apart, none returning: open space.
  LaserScan open = OneBeam(30.0f, 30.0f);
  open.angle_min = -0.003f;
  open.angle_increment = 0.001f;
  open.ranges.assign(7, 30.0f);
  grid.InsertScan({0.025, 0.025, 0.0}, open);
  EXPECT_EQ(grid.State({10, 0}), CellState::kUnknown);          // one miss: undecided
  EXPECT_NEAR(grid.LogOdds({10, 0}), options.log_odds_miss, 1e-6);
  EXPECT_TRUE(std::isnan(grid.LogOdds({25, 0})));
  for (int x = 0; x < 30; ++x) EXPECT_NE(grid.State({x, 0}), CellState::kOccupied);

  OccupancyGrid untouched(options);
  untouched.InsertScan({0.025, 0.025, 0.0}, OneBeam(0.05f));  // below range_min
  EXPECT_EQ(untouched.ObservedCellCount(), 0u);

  // A lone dropout among returns (a dark surface) clears nothing beyond the returns.
  OccupancyGrid dark(options);
  LaserScan scattered = open;
  scattered.ranges = {0.5f, 0.5f, 0.5f, 30.0f, 0.5f, 0.5f, 0.5f};
  dark.InsertScan({0.025, 0.025, 0.0}, scattered);
  EXPECT_TRUE(std::isnan(dark.LogOdds({15, 0})));
}

TEST(OccupancyGrid, WorksAtNegativeCoordinatesAcrossTileBorders) {
  OccupancyGrid grid(OccupancyGrid::Options{});
  const double resolution = grid.resolution();
  // From x = -0.5 m a 1 m beam crosses the tile border at 0 and returns at +0.5 m.
  grid.InsertScan({-0.5 + resolution / 2, -3.2 + resolution / 2, 0.0}, OneBeam(1.0f));
  EXPECT_EQ(grid.State(grid.CellOf({0.51, -3.17})), CellState::kOccupied);
  EXPECT_NEAR(grid.LogOdds(grid.CellOf({-0.2, -3.17})), grid.options().log_odds_miss, 1e-6);
  EXPECT_NEAR(grid.LogOdds(grid.CellOf({0.2, -3.17})), grid.options().log_odds_miss, 1e-6);
  EXPECT_EQ(grid.CellOf({-0.01, -0.01}), (CellIndex{-1, -1}));
  EXPECT_EQ(grid.TileCount(), 2u);
}

TEST(OccupancyGrid, TracksDirtyTilesUntilCleared) {
  OccupancyGrid grid(OccupancyGrid::Options{});
  EXPECT_TRUE(grid.DirtyTiles().empty());
  grid.InsertScan({0.025, 0.025, 0.0}, OneBeam(1.0f));
  EXPECT_EQ(grid.DirtyTiles().size(), 1u);
  grid.ClearDirtyTiles();
  EXPECT_TRUE(grid.DirtyTiles().empty());
  grid.InsertScan({0.025, 0.025, 0.0}, OneBeam(5.0f));  // reaches the next tile
  EXPECT_EQ(grid.DirtyTiles().size(), 2u);
  // Written again after being stored, the tile last written is dirty again (the grid
  // caches it: the cache must not hide the write).
  grid.ClearDirtyTiles();
  grid.InsertScan({3.3, 0.025, 0.0}, OneBeam(0.1f));  // within the second tile only
  EXPECT_EQ(grid.DirtyTiles().size(), 1u);
}

TEST(OccupancyGrid, ItsStoredCellsComeInOneOrderHoweverItsTilesWereMadeOrLoaded) {
  OccupancyGrid scanned(OccupancyGrid::Options{});
  for (double x : {0.0, 6.0, -5.0, 12.0}) scanned.InsertScan({x, x / 2.0, 0.0}, OneBeam(4.0f));
  std::vector<OccupancyGrid::TileKey> keys = scanned.TileKeys();
  ASSERT_GT(keys.size(), 4u);
  // Restored in the opposite order, as a store may hand them back.
  OccupancyGrid restored(OccupancyGrid::Options{});
  for (auto key = keys.rbegin(); key != keys.rend(); ++key) restored.RestoreTile(*key, *scanned.FindTile(*key));
  auto cells_of = [](const OccupancyGrid& grid) {
    std::vector<std::pair<int32_t, int32_t>> cells;
    grid.ForEachStoredCell([&](const CellIndex& c, float log_odds) {
      if (!std::isnan(log_odds)) cells.emplace_back(c.x, c.y);
    });
    return cells;
  };
  EXPECT_EQ(cells_of(restored), cells_of(scanned));
  EXPECT_EQ(restored.TileKeys().size(), keys.size());
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    return std::tie(a.ty, a.tx) < std::tie(b.ty, b.tx);
  }));
}

}  // namespace
}  // namespace semap
