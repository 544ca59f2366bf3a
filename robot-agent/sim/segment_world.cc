#include "robot-agent/sim/segment_world.h"

#include "robot-agent/sim/shape.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace semap::sim {

void SegmentWorld::AddRectangle(const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  const Eigen::Vector2d a = min, b{max.x(), min.y()}, c = max, d{min.x(), max.y()};
  AddSegment(a, b);
  AddSegment(b, c);
  AddSegment(c, d);
  AddSegment(d, a);
}

std::optional<double> SegmentWorld::CastRay(const Eigen::Vector2d& origin,
                                            const Eigen::Vector2d& direction,
                                            double max_range) const {
  std::optional<double> nearest;
  for (const Segment& s : segments_) {
    const std::optional<double> t = IntersectSegment(origin, direction, s.a, s.b);
    if (t && *t <= max_range && (!nearest || *t < *nearest)) nearest = t;
  }
  return nearest;
}

LaserScan SimulateScan(const SegmentWorld& world, const Pose2& map_from_robot,
                       const LaserModel& laser, std::mt19937_64& rng) {
  LaserScan scan;
  scan.angle_min = static_cast<float>(laser.angle_min);
  scan.angle_increment = static_cast<float>(laser.angle_increment);
  scan.range_min = static_cast<float>(laser.range_min);
  scan.range_max = static_cast<float>(laser.range_max);
  scan.sensor_pose = laser.sensor_pose;
  scan.ranges.resize(laser.beams);
  const Pose2 map_from_sensor = map_from_robot * laser.sensor_pose;
  std::normal_distribution<double> noise(0.0, laser.noise_sigma_m);
  for (int i = 0; i < laser.beams; ++i) {
    // The beam angle the scan will report, so the simulated and reported geometry agree.
    const double a = map_from_sensor.theta + scan.BeamAngle(static_cast<std::size_t>(i));
    const Eigen::Vector2d direction(std::cos(a), std::sin(a));
    const std::optional<double> hit = world.CastRay(map_from_sensor.translation(), direction, laser.range_max);
    double range = laser.range_max;
    if (hit) range = std::clamp(*hit + noise(rng), laser.range_min, laser.range_max);
    scan.ranges[i] = static_cast<float>(range);
  }
  return scan;
}

}  // namespace semap::sim
