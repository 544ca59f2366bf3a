#include "storage/map_tile_repository.h"

#include <cstring>
#include <optional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot-agent/sim/room_scenario.h"
#include "storage/site_repository.h"

namespace semap::storage {
namespace {

using ::testing::HasSubstr;

class MapTileRepositoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = Database::OpenInMemory();
    ASSERT_TRUE(opened.ok());
    db_ = std::move(*opened);
    ASSERT_TRUE(SiteRepository(*db_).Create({"lab", "", 0.05, 0}).ok());
    for (const SensorFrame& f : sim::RoomFrames(sim::RoomScenario{}, "lab", "s")) {
      grid_.InsertScan(f.odometry, *f.scan);
    }
  }
  std::unique_ptr<Database> db_;
  OccupancyGrid grid_{OccupancyGrid::Options{}};
};

TEST_F(MapTileRepositoryTest, TilesRoundTripBitForBit) {
  MapTileRepository repo(*db_);
  ASSERT_GT(grid_.TileCount(), 1u);
  ASSERT_TRUE(repo.SaveTiles("lab", grid_, grid_.DirtyTiles(), 1.0).ok());
  OccupancyGrid loaded(OccupancyGrid::Options{});
  ASSERT_TRUE(repo.LoadTiles("lab", loaded).ok());
  ASSERT_EQ(loaded.TileCount(), grid_.TileCount());
  for (const OccupancyGrid::TileKey& key : grid_.TileKeys()) {
    ASSERT_NE(loaded.FindTile(key), nullptr);
    // memcmp, because unobserved cells are NaN and NaN != NaN.
    EXPECT_EQ(std::memcmp(grid_.FindTile(key)->data(), loaded.FindTile(key)->data(),
                          sizeof(OccupancyGrid::TileCells)), 0);
  }
  EXPECT_EQ(loaded.ObservedCellCount(), grid_.ObservedCellCount());
}

TEST_F(MapTileRepositoryTest, TheCellsReturnCountsRoundTripAndAFileWithoutThemLoadsWithNone) {
  MapTileRepository repo(*db_);
  ASSERT_TRUE(repo.SaveTiles("lab", grid_, grid_.DirtyTiles(), 1.0).ok());
  OccupancyGrid loaded(OccupancyGrid::Options{});
  ASSERT_TRUE(repo.LoadTiles("lab", loaded).ok());
  std::size_t counted = 0;
  for (const OccupancyGrid::TileKey& key : grid_.TileKeys()) {
    const OccupancyGrid::TileCounts* counts = grid_.FindTileCounts(key);
    ASSERT_NE(loaded.FindTileCounts(key), nullptr);
    EXPECT_EQ(*loaded.FindTileCounts(key), *counts);
    for (uint16_t n : *counts) counted += n > 0;
  }
  EXPECT_GT(counted, 1000u) << "the room's scans counted returns and crossings";
  // A cell of the room's wall returns in most scans that see it: structure, after a
  // restart as before it.
  std::optional<CellIndex> wall;
  grid_.ForEachStoredCell([&](const CellIndex& cell, float) {
    if (!wall && grid_.ReturnShare(cell) > 0.5) wall = cell;
  });
  ASSERT_TRUE(wall.has_value());
  EXPECT_DOUBLE_EQ(loaded.ReturnShare(*wall), grid_.ReturnShare(*wall));
  // Files stored before the counts were kept have none: their tiles load, counting none.
  ASSERT_TRUE(db_->WriteTransaction([&] { return db_->Execute("DELETE FROM map_tiles WHERE layer = 'return_counts'"); }).ok());
  OccupancyGrid older(OccupancyGrid::Options{});
  ASSERT_TRUE(repo.LoadTiles("lab", older).ok());
  EXPECT_EQ(older.TileCount(), grid_.TileCount());
  EXPECT_EQ(older.ReturnShare(*wall), 0.0);
}

TEST_F(MapTileRepositoryTest, AFailedSaveStoresNoTileAtAll) {
  MapTileRepository repo(*db_);
  // Refuse the third tile written, as a full disk might.
  ASSERT_TRUE(db_->WriteTransaction([&] {
    return db_->Execute(
        "CREATE TRIGGER third_fails BEFORE INSERT ON map_tiles "
        "WHEN (SELECT count(*) FROM map_tiles) >= 2 BEGIN SELECT RAISE(ABORT, 'disk full'); END");
  }).ok());
  const absl::Status saved = repo.SaveTiles("lab", grid_, grid_.DirtyTiles(), 1.0);
  ASSERT_GE(grid_.DirtyTiles().size(), 3u);
  EXPECT_FALSE(saved.ok());
  OccupancyGrid loaded(OccupancyGrid::Options{});
  ASSERT_TRUE(repo.LoadTiles("lab", loaded).ok());
  EXPECT_EQ(loaded.TileCount(), 0u);
}

TEST_F(MapTileRepositoryTest, ATruncatedTileIsDataLossAndLeavesTheGridUntouched) {
  MapTileRepository repo(*db_);
  ASSERT_TRUE(repo.SaveTiles("lab", grid_, grid_.DirtyTiles(), 1.0).ok());
  ASSERT_TRUE(db_->WriteTransaction([&] {
    return db_->Execute("UPDATE map_tiles SET cells = substr(cells, 1, 100) WHERE tile_x = 0 AND tile_y = 0");
  }).ok());
  OccupancyGrid loaded(OccupancyGrid::Options{});
  const absl::Status status = repo.LoadTiles("lab", loaded);
  EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(std::string(status.message()), HasSubstr("map tile (0, 0) of site 'lab' has 100 bytes"));
  EXPECT_EQ(loaded.TileCount(), 0u);
}

}  // namespace
}  // namespace semap::storage
