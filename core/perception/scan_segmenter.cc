#include "core/perception/scan_segmenter.h"

#include <cmath>

#include "core/sensors/beam_directions.h"

namespace semap {

std::vector<ScanSegment> ScanSegmenter::Segment(const LaserScan& scan, const Pose2& map_from_robot) const {
  const std::size_t n = scan.ranges.size();
  // Split on discontinuities; a beam without a return is one too.
  struct Split {
    std::size_t first, last;
  };
  std::vector<Split> splits;
  std::vector<Eigen::Vector2d> sensor_points(n);
  const BeamDirections& directions = DirectionsOf(scan);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = scan.ranges[i];
    sensor_points[i] = {r * directions.cos[i], r * directions.sin[i]};
  }
  std::size_t start = n;  // n: no split open
  for (std::size_t i = 0; i <= n; ++i) {
    const bool valid = i < n && scan.IsReturn(scan.ranges[i]);
    const bool jump = valid && start < n && (sensor_points[i] - sensor_points[i - 1]).norm() > options_.jump_m;
    if (start < n && (!valid || jump)) {
      splits.push_back({start, i - 1});
      start = n;
    }
    if (valid && start == n) start = i;
  }
  std::vector<ScanSegment> segments;
  const Pose2 map_from_sensor = map_from_robot * scan.sensor_pose;
  for (std::size_t k = 0; k < splits.size(); ++k) {
    const Split& s = splits[k];
    if (s.last - s.first + 1 < options_.min_points) continue;
    if (s.first == 0 || s.last == n - 1) continue;  // at the edge of the field of view
    const double chord = (sensor_points[s.last] - sensor_points[s.first]).norm();
    if (chord < options_.min_chord_m || chord > options_.max_chord_m) continue;
    // Occluded when the neighbouring split's adjacent end is nearer to the robot than
    // this split's end: something in front hides part of it.
    auto nearer = [&](std::size_t outside, std::size_t edge) {
      const float r = scan.ranges[outside];
      return scan.IsReturn(r) && r < scan.ranges[edge];
    };
    if (nearer(s.first - 1, s.first) || nearer(s.last + 1, s.last)) continue;
    ScanSegment segment{s.first, s.last, {}};
    for (std::size_t i = s.first; i <= s.last; ++i) segment.points.push_back(map_from_sensor * sensor_points[i]);
    segments.push_back(std::move(segment));
  }
  return segments;
}

}  // namespace semap
