#include "robot-agent/sim/segment_world.h"

#include "robot-agent/sim/shape.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "absl/strings/str_cat.h"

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

LaserModel SickLmsLaser() {
  constexpr double kHalfDegree = std::numbers::pi / 360.0;
  LaserModel sick;
  sick.beams = 361;
  sick.angle_min = -std::numbers::pi / 2;
  sick.angle_increment = kHalfDegree;
  sick.range_min = 0.1;
  sick.range_max = 80.0;
  sick.noise_sigma_m = 0.01;
  sick.far_noise_sigma_m = 0.03;
  return sick;
}

absl::StatusOr<LaserModel> LaserByName(const std::string& name) {
  if (name == "hokuyo") return LaserModel{};
  if (name == "sick") return SickLmsLaser();
  return absl::InvalidArgumentError(absl::StrCat("unknown laser '", name,
                                                 "'; use hokuyo (270 degrees, 1081 beams) or sick (180 degrees, 361 beams)"));
}

}  // namespace semap::sim
