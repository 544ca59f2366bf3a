#include "core/mapping/static_map.h"

#include <cmath>

namespace semap {

OccupancyGrid::Options StaticMap::GridOptions(const Options& options) {
  OccupancyGrid::Options grid = options.grid;
  grid.resolution_m = options.resolution_m;
  grid.free_lock_log_odds = options.free_lock_log_odds;
  grid.no_return_clear_range_m = options.no_return_clear_range_m;
  return grid;
}

void StaticMap::InsertLocalisedScan(const Pose2& map_from_robot, const LaserScan& scan) {
  OccupancyGrid::Insertion insertion;
  insertion.rewrites_known_cells = false;
  grid_.InsertScan(map_from_robot, scan, insertion);
}

bool StaticMap::IsLockedFree(const CellIndex& cell) const {
  const float l = grid_.LogOdds(cell);
  return !std::isnan(l) && l <= grid_.options().free_lock_log_odds;
}

}  // namespace semap
