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

}  // namespace semap::sim
