#include "core/mapping/static_map.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace semap {

OccupancyGrid::Options StaticMap::GridOptions(const Options& options) {
  OccupancyGrid::Options grid = options.grid;
  grid.resolution_m = options.resolution_m;
  grid.free_lock_log_odds = options.free_lock_log_odds;
  grid.no_return_clear_range_m = options.no_return_clear_range_m;
  return grid;
}

LaserScan StaticMap::WithinMappingRange(const LaserScan& scan) const {
  const float range = static_cast<float>(options_.mapping_range_m);
  if (scan.range_max <= range) return scan;
  LaserScan mapped = scan;
  mapped.range_max = range;
  for (float& r : mapped.ranges) r = std::min(r, range);
  return mapped;
}

absl::Status StaticMap::CheckExtent(const Pose2& map_from_robot, const LaserScan& scan,
                                    absl::string_view pose_field) const {
  const LaserScan mapped = WithinMappingRange(scan);
  const Pose2 map_from_sensor = map_from_robot * mapped.sensor_pose;
  const Eigen::Vector2d origin = map_from_sensor.translation();
  CellBounds span = OccupancyGrid::TileCellsOf(grid_.CellOf(origin));
  if (const std::optional<CellBounds> extent = grid_.TileExtent()) span.Include(*extent);
  const double max_cells = options_.max_side_m / grid_.resolution();
  auto too_wide = [&](const CellBounds& b) { return b.width() > max_cells || b.height() > max_cells; };
  auto refusal = [&](absl::string_view what, const CellBounds& b) {
    return absl::OutOfRangeError(absl::StrCat(
        what, "; the map would then span ", b.width() * grid_.resolution(), " x ", b.height() * grid_.resolution(),
        " m, and a site's map spans at most ", options_.max_side_m, " m along each axis"));
  };
  if (too_wide(span)) {
    return refusal(absl::StrCat(pose_field, " puts the sensor at (", origin.x(), ", ", origin.y(), ") m"), span);
  }
  // Most scans are far inside the limit: the farthest reach all round fits, and no beam
  // needs placing (a tenth of the exact check's cost).
  double farthest = 0.0;
  for (std::size_t i = 0; i < mapped.ranges.size(); ++i) farthest = std::max(farthest, grid_.BeamReach(mapped, i));
  CellBounds all_round = span;
  all_round.Include(OccupancyGrid::TileCellsOf(grid_.CellOf(origin - Eigen::Vector2d::Constant(farthest))));
  all_round.Include(OccupancyGrid::TileCellsOf(grid_.CellOf(origin + Eigen::Vector2d::Constant(farthest))));
  if (!too_wide(all_round)) return absl::OkStatus();
  for (std::size_t i = 0; i < mapped.ranges.size(); ++i) {
    const double reach = grid_.BeamReach(mapped, i), a = mapped.BeamAngle(i);
    if (reach <= 0.0) continue;
    const Eigen::Vector2d end = map_from_sensor * Eigen::Vector2d(reach * std::cos(a), reach * std::sin(a));
    span.Include(OccupancyGrid::TileCellsOf(grid_.CellOf(end)));
    if (too_wide(span)) {
      return refusal(absl::StrCat("scan.ranges[", i, "] (", scan.ranges[i], " m) reaches (", end.x(), ", ", end.y(),
                                  ") m"),
                     span);
    }
  }
  return absl::OkStatus();
}

void StaticMap::InsertScan(const Pose2& map_from_robot, const LaserScan& scan) {
  if (!CheckExtent(map_from_robot, scan, "the pose").ok()) return;
  grid_.InsertScan(map_from_robot, WithinMappingRange(scan));
}

void StaticMap::InsertLocalisedScan(const Pose2& map_from_robot, const LaserScan& scan) {
  if (!CheckExtent(map_from_robot, scan, "the pose").ok()) return;
  OccupancyGrid::Insertion insertion;
  insertion.rewrites_known_cells = false;
  grid_.InsertScan(map_from_robot, WithinMappingRange(scan), insertion);
}

bool StaticMap::IsLockedFree(const CellIndex& cell) const {
  const float l = grid_.LogOdds(cell);
  return !std::isnan(l) && l <= grid_.options().free_lock_log_odds;
}

}  // namespace semap
