#include "core/mapping/free_cells.h"

#include <algorithm>
#include <tuple>
#include <utility>

namespace semap {
namespace {

bool KeyBefore(const OccupancyGrid::TileKey& a, const OccupancyGrid::TileKey& b) {
  return std::tie(a.ty, a.tx) < std::tie(b.ty, b.tx);  // TileKeys' order
}

}  // namespace

FreeCells::TileCentres FreeCells::Take(const OccupancyGrid& grid, const OccupancyGrid::TileKey& key) {
  TileCentres taken{key, grid.FreeStamp(key), {}};
  const OccupancyGrid::TileCells& cells = *grid.FindTile(key);
  const float free_below = grid.free_log_odds();
  for (int i = 0; i < OccupancyGrid::kTileCells; ++i) {
    if (!(cells[i] < free_below)) continue;  // NaN (unobserved) is not free
    const CellIndex cell{key.tx * OccupancyGrid::kTileSide + i % OccupancyGrid::kTileSide,
                         key.ty * OccupancyGrid::kTileSide + i / OccupancyGrid::kTileSide};
    taken.centres.push_back(grid.CellCentre(cell));
  }
  return taken;
}

bool FreeCells::Update(const OccupancyGrid& grid) {
  if (grid_ == &grid && free_version_ == grid.free_version()) return false;
  if (grid_ != &grid) tiles_.clear();
  // The grid's tiles and the ones taken before are both in TileKeys' order: walked
  // together, a tile taken at its current stamp is kept as it is.
  std::vector<TileCentres> updated;
  const std::vector<OccupancyGrid::TileKey> keys = grid.TileKeys();
  updated.reserve(keys.size());
  auto before = tiles_.begin();
  for (const OccupancyGrid::TileKey& key : keys) {
    while (before != tiles_.end() && KeyBefore(before->key, key)) ++before;
    if (before != tiles_.end() && before->key == key && before->free_stamp == grid.FreeStamp(key)) {
      updated.push_back(std::move(*before));
    } else {
      updated.push_back(Take(grid, key));
      ++tiles_rebuilt_;
    }
  }
  tiles_ = std::move(updated);
  ends_.clear();
  std::size_t total = 0;
  for (const TileCentres& tile : tiles_) ends_.push_back(total += tile.centres.size());
  grid_ = &grid;
  free_version_ = grid.free_version();
  return true;
}

const Eigen::Vector2d& FreeCells::operator[](std::size_t i) const {
  // The first tile whose free cells end beyond i holds it.
  const auto tile = static_cast<std::size_t>(std::upper_bound(ends_.begin(), ends_.end(), i) - ends_.begin());
  const std::size_t first = tile == 0 ? 0 : ends_[tile - 1];
  return tiles_[tile].centres[i - first];
}

}  // namespace semap
