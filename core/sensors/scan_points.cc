#include "core/sensors/scan_points.h"

#include "core/sensors/beam_directions.h"

namespace semap {

std::vector<Eigen::Vector2d> ScanEndpoints(const LaserScan& scan, const Pose2& map_from_robot) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.ranges.size());
  const Pose2 map_from_sensor = map_from_robot * scan.sensor_pose;
  const BeamDirections& directions = DirectionsOf(scan);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!scan.IsReturn(r)) continue;
    points.push_back(map_from_sensor * Eigen::Vector2d(r * directions.cos[i], r * directions.sin[i]));
  }
  return points;
}

}  // namespace semap
