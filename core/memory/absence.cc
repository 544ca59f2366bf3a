#include "core/memory/absence.h"

#include <cmath>

namespace semap {

PlaceLook LookAtPlace(const LaserScan& scan, const Pose2& map_from_robot, const Eigen::Vector2d& place,
                      const AbsenceOptions& options) {
  if (scan.ranges.empty() || !(scan.angle_increment > 0.0f)) return PlaceLook::kNotSeen;
  const Pose2 map_from_sensor = map_from_robot * scan.sensor_pose;
  const Eigen::Vector2d local = map_from_sensor.Inverse() * place;
  const double distance = local.norm();
  if (distance < options.min_distance_m || distance > options.max_distance_m) return PlaceLook::kNotSeen;
  const double reach = distance + options.pass_margin_m;
  // Beyond the laser's range a pass cannot be told from a miss.
  if (reach >= scan.range_max) return PlaceLook::kNotSeen;
  const double bearing = std::atan2(local.y(), local.x());
  const double half_angle = std::atan2(options.half_width_m, distance);
  const double first = std::ceil((bearing - half_angle - scan.angle_min) / scan.angle_increment);
  const double last = std::floor((bearing + half_angle - scan.angle_min) / scan.angle_increment);
  const double beams = static_cast<double>(scan.ranges.size());
  if (last < first || first < 0.0 || last >= beams) return PlaceLook::kNotSeen;  // not all in view
  PlaceLook look = PlaceLook::kSeenThrough;
  for (auto i = static_cast<std::size_t>(first); i <= static_cast<std::size_t>(last); ++i) {
    const float r = scan.ranges[i];
    if (std::isnan(r) || r < scan.range_min) {
      look = PlaceLook::kNotSeen;  // an unreadable beam says nothing
    } else if (scan.IsReturn(r) && r < reach) {
      // A return from within the place is something there; one well in front hides it.
      if (r >= distance - options.half_width_m) return PlaceLook::kSomethingThere;
      look = PlaceLook::kNotSeen;
    }
  }
  return look;
}

}  // namespace semap
