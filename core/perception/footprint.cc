#include "core/perception/footprint.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>

namespace semap {

Eigen::Vector2d Footprint(const Track& track, const DistanceField& static_map, const FootprintOptions& options) {
  if (track.views.empty()) return track.centroid;
  const Eigen::Vector2d last = track.views.back().detection.centroid;
  std::set<std::pair<int64_t, int64_t>> cells;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const TrackView& view : track.views) {
    if ((view.detection.centroid - last).norm() > options.still_radius_m) continue;
    view.ForEachPoint([&](const Eigen::Vector2d& p) {
      if (static_map.Distance(p) <= options.wall_clearance_m) return;
      const std::pair<int64_t, int64_t> cell{static_cast<int64_t>(std::floor(p.x() / options.cell_m)),
                                             static_cast<int64_t>(std::floor(p.y() / options.cell_m))};
      if (cells.insert(cell).second) sum += (Eigen::Vector2d(cell.first, cell.second).array() + 0.5).matrix() * options.cell_m;
    });
  }
  return cells.empty() ? last : Eigen::Vector2d(sum / static_cast<double>(cells.size()));
}

}  // namespace semap
