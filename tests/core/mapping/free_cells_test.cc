// The localiser's free cells: every free cell's centre, in the tiles' order, kept up to
// date tile by tile, and always what taking them afresh gives.

#include "core/mapping/free_cells.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "core/mapping/static_map.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"
#include "tests/support/scans.h"

namespace semap {
namespace {

// Every free cell's centre, walked cell by cell over the grid: what FreeCells must hold.
std::vector<Eigen::Vector2d> EveryFreeCentre(const OccupancyGrid& grid) {
  std::vector<Eigen::Vector2d> centres;
  grid.ForEachStoredCell([&](const CellIndex& cell, float log_odds) {
    if (log_odds < grid.free_log_odds()) centres.push_back(grid.CellCentre(cell));
  });
  return centres;
}

TEST(FreeCells, AreTheCentresOfTheFreeCells) {
  StaticMap map{StaticMap::Options{}};
  for (int i = 0; i < 3; ++i) map.InsertScan({0.025, 0.025, 0.0}, testing::OneBeam(1.0f));
  const FreeCells free(map.grid());
  // The beam crossed cells (0, 0) to (19, 0); its return is in (20, 0).
  ASSERT_EQ(free.size(), 20u);
  for (std::size_t i = 0; i < free.size(); ++i) {
    EXPECT_EQ(free[i], map.grid().CellCentre({static_cast<int32_t>(i), 0})) << i;
  }
  EXPECT_TRUE(FreeCells().empty());
}

// Over the house's first day mapped and its second localised, the free cells kept up to
// date equal, centre for centre and in order, every free cell of the grid walked cell by
// cell (the tiles' order, then the cells');
// and keeping them took far fewer tiles than taking every tile at each change would.
TEST(FreeCells, KeptUpToDateTheyAreWhatTakingThemAfreshGives) {
  std::unique_ptr<sim::ScenarioRunner> runner = *sim::ScenarioRunner::Create(sim::HouseDays(3, 2));
  StaticMap map{StaticMap::Options{}};
  FreeCells kept;
  int frames = 0, compared = 0;
  uint64_t tiles_if_taken_afresh = 0;
  while (std::optional<sim::SimFrame> f = runner->Next()) {
    if (f->truth.run == 0) {
      map.InsertScan(f->truth.robot_pose, *f->frame.scan);
    } else {
      map.InsertLocalisedScan(f->truth.robot_pose, *f->frame.scan);
    }
    if (kept.Update(map.grid())) tiles_if_taken_afresh += map.grid().TileCount();
    EXPECT_FALSE(kept.Update(map.grid())) << "nothing changed since";
    if (++frames % 40 != 0) continue;
    const std::vector<Eigen::Vector2d> every = EveryFreeCentre(map.grid());
    ASSERT_EQ(kept.size(), every.size()) << "frame " << frames;
    std::size_t differing = 0;
    for (std::size_t i = 0; i < every.size(); ++i) differing += kept[i] != every[i];
    EXPECT_EQ(differing, 0u) << "frame " << frames;
    ++compared;
  }
  ASSERT_GE(compared, 20);
  EXPECT_GT(kept.size(), 10000u) << "a house has many free cells";
  EXPECT_LT(kept.tiles_rebuilt() * 3, tiles_if_taken_afresh)
      << kept.tiles_rebuilt() << " tiles taken, against " << tiles_if_taken_afresh;
}

// A restored tile (a site loaded from storage) is taken again.
TEST(FreeCells, ARestoredTileIsTakenAgain) {
  StaticMap map{StaticMap::Options{}};
  for (int i = 0; i < 3; ++i) map.InsertScan({0.025, 0.025, 0.0}, testing::OneBeam(1.0f));
  FreeCells free(map.grid());
  OccupancyGrid::TileCells cells = *map.grid().FindTile({0, 0});
  cells[1] = map.grid().occupied_log_odds() + 1.0f;  // cell (1, 0) occupied now
  map.mutable_grid().RestoreTile({0, 0}, cells);
  EXPECT_TRUE(free.Update(map.grid()));
  EXPECT_EQ(free.size(), 19u);
  EXPECT_EQ(free[1], map.grid().CellCentre({2, 0}));
}

}  // namespace
}  // namespace semap
