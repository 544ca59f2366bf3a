#include "core/sensors/scan_points.h"

#include <cmath>

namespace semap {

std::vector<Eigen::Vector2d> ScanEndpoints(const LaserScan& scan, const Pose2& map_from_robot) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.ranges.size());
  const Pose2 map_from_sensor = map_from_robot * scan.sensor_pose;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!scan.IsReturn(r)) continue;
    const double a = scan.BeamAngle(i);
    points.push_back(map_from_sensor * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)));
  }
  return points;
}

}  // namespace semap
