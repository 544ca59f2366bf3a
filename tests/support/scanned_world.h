#ifndef SEMAP_TESTS_SUPPORT_SCANNED_WORLD_H_
#define SEMAP_TESTS_SUPPORT_SCANNED_WORLD_H_

#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "core/mapping/occupancy_grid.h"
#include "robot-agent/sim/segment_world.h"

namespace semap::testing {

// The occupancy grid of walls scanned all round, without noise, from each of the points:
// a map whose free and occupied cells are known, for the tests of what is planned on it.
inline OccupancyGrid ScannedWorld(const sim::SegmentWorld& world, const std::vector<Eigen::Vector2d>& from) {
  constexpr int kBeams = 1440;
  constexpr double kRange = 20.0;
  constexpr int kScansPerPlace = 3;  // enough returns to make a wall occupied
  LaserScan scan;
  scan.angle_min = static_cast<float>(-std::numbers::pi);
  scan.angle_increment = static_cast<float>(2 * std::numbers::pi / kBeams);
  scan.range_min = 0.05f;
  scan.range_max = static_cast<float>(kRange);
  scan.ranges.resize(kBeams);
  OccupancyGrid grid(OccupancyGrid::Options{});
  for (const Eigen::Vector2d& p : from) {
    for (int b = 0; b < kBeams; ++b) {
      const double a = scan.BeamAngle(static_cast<std::size_t>(b));
      scan.ranges[b] = static_cast<float>(world.CastRay(p, {std::cos(a), std::sin(a)}, kRange).value_or(kRange));
    }
    for (int k = 0; k < kScansPerPlace; ++k) grid.InsertScan({p.x(), p.y(), 0.0}, scan);
  }
  return grid;
}

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_SCANNED_WORLD_H_
