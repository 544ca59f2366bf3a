#include "core/sensors/beam_directions.h"

#include <array>
#include <cmath>
#include <cstddef>

namespace semap {
namespace {

// A worker serving several robots with different lasers keeps each one's directions.
constexpr std::size_t kGeometriesKept = 4;

struct Geometry {
  float angle_min = 0.0f;
  float angle_increment = 0.0f;
  std::size_t beams = 0;
  bool operator==(const Geometry&) const = default;
};

struct Cached {
  Geometry geometry;
  BeamDirections directions;
  bool filled = false;
};

}  // namespace

const BeamDirections& DirectionsOf(const LaserScan& scan) {
  thread_local std::array<Cached, kGeometriesKept> cache;
  thread_local std::size_t next = 0;  // the slot the next new geometry takes
  const Geometry geometry{scan.angle_min, scan.angle_increment, scan.ranges.size()};
  for (const Cached& c : cache) {
    if (c.filled && c.geometry == geometry) return c.directions;
  }
  Cached& slot = cache[next];
  next = (next + 1) % kGeometriesKept;
  slot.geometry = geometry;
  slot.filled = true;
  slot.directions.cos.resize(geometry.beams);
  slot.directions.sin.resize(geometry.beams);
  for (std::size_t i = 0; i < geometry.beams; ++i) {
    const double a = scan.BeamAngle(i);
    slot.directions.cos[i] = std::cos(a);
    slot.directions.sin[i] = std::sin(a);
  }
  return slot.directions;
}

}  // namespace semap
