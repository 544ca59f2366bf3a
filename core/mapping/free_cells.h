#ifndef SEMAP_CORE_MAPPING_FREE_CELLS_H_
#define SEMAP_CORE_MAPPING_FREE_CELLS_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/mapping/occupancy_grid.h"

namespace semap {

// The map-frame centres of a grid's free cells, where a robot can be: the localiser draws
// its uniform hypotheses among them. Tile by tile, in ForEachStoredCell's order (a
// restarted site must draw the same cells), and kept up to date by rebuilding only the
// tiles whose free cells changed: taking every free cell of a real log's map again
// whenever a few changed was a tenth of a localised frame.
class FreeCells {
 public:
  FreeCells() = default;
  explicit FreeCells(const OccupancyGrid& grid) { Update(grid); }

  // Brings the list up to date with the grid; returns whether anything was rebuilt.
  bool Update(const OccupancyGrid& grid);

  std::size_t size() const { return ends_.empty() ? 0 : ends_.back(); }
  bool empty() const { return size() == 0; }
  // The i-th centre, i < size(): a binary search over the tiles.
  const Eigen::Vector2d& operator[](std::size_t i) const;

  // Tiles whose free cells were taken again, over every Update: what the tile stamps save.
  uint64_t tiles_rebuilt() const { return tiles_rebuilt_; }

 private:
  struct TileCentres {
    OccupancyGrid::TileKey key;
    uint64_t free_stamp = 0;  // the grid's FreeStamp of the tile when it was taken
    std::vector<Eigen::Vector2d> centres;
  };
  static TileCentres Take(const OccupancyGrid& grid, const OccupancyGrid::TileKey& key);

  std::vector<TileCentres> tiles_;  // in TileKeys order, tiles without free cells included
  std::vector<std::size_t> ends_;   // ends_[t]: free cells in tiles 0..t
  const OccupancyGrid* grid_ = nullptr;
  uint64_t free_version_ = 0;
  uint64_t tiles_rebuilt_ = 0;
};

}  // namespace semap

#endif  // SEMAP_CORE_MAPPING_FREE_CELLS_H_
