#ifndef SEMAP_STORAGE_MAP_TILE_REPOSITORY_H_
#define SEMAP_STORAGE_MAP_TILE_REPOSITORY_H_

#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/status.h"
#include "core/mapping/occupancy_grid.h"
#include "storage/database.h"

namespace semap::storage {

// The static-map aggregate of a site: its grid, stored tile by tile so that an update
// writes only the tiles a scan touched.
class MapTileRepository {
 public:
  // The layer names of the occupancy grid's log-odds tiles, and of their return counts
  // (OccupancyGrid::TileCounts).
  static constexpr absl::string_view kOccupancyLayer = "occupancy";
  static constexpr absl::string_view kReturnCountsLayer = "return_counts";

  explicit MapTileRepository(Database& db) : db_(db) {}

  // Writes the given tiles of the grid (their cells and return counts, inserting or
  // replacing them) in one transaction.
  absl::Status SaveTiles(absl::string_view site_id, const OccupancyGrid& grid,
                         const std::vector<OccupancyGrid::TileKey>& keys, double now);
  // Restores every stored tile of the site into the grid, with its counts where stored. A
  // tile blob of the wrong size is DATA_LOSS naming the tile: the grid is not touched then.
  absl::Status LoadTiles(absl::string_view site_id, OccupancyGrid& grid);

 private:
  Database& db_;
};

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_MAP_TILE_REPOSITORY_H_
