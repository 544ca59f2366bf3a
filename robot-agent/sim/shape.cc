#include "robot-agent/sim/shape.h"

#include <algorithm>
#include <cmath>

namespace semap::sim {
namespace {

// The crossings of a 2D line with a part's outline, in order of distance. A fixed buffer:
// this runs per beam and per pixel, where a heap allocation would cost more than the
// geometry. Catalogue polygons have at most kMaxCrossings vertices.
constexpr int kMaxCrossings = 16;
struct Crossings {
  std::array<Hit2, kMaxCrossings> hits;
  int count = 0;
  void Add(const Hit2& h) {
    if (count < kMaxCrossings) hits[count++] = h;
  }
  const Hit2* begin() const { return hits.data(); }
  const Hit2* end() const { return hits.data() + count; }
};

// The entry and exit distances of the 2D line o + t d (t >= 0) through the part, in order,
// with the outward normal at each: every crossing, so that prisms can test each against z.
Crossings CrossingsOf(const Part& part, const Eigen::Vector2d& o, const Eigen::Vector2d& d) {
  Crossings hits;
  if (part.kind == Part::Kind::kDisc) {
    // |o + t d - c|^2 = r^2 with |d| possibly < 1 (a 3D ray's horizontal part).
    const Eigen::Vector2d f = o - part.centre;
    const double a = d.squaredNorm(), b = 2.0 * f.dot(d), c = f.squaredNorm() - part.radius * part.radius;
    const double discriminant = b * b - 4 * a * c;
    if (a < 1e-18 || discriminant < 0) return hits;
    const double root = std::sqrt(discriminant);
    for (double t : {(-b - root) / (2 * a), (-b + root) / (2 * a)}) {
      if (t >= 0) hits.Add({t, (o + t * d - part.centre).normalized()});
    }
    return hits;
  }
  const std::size_t n = part.polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = part.polygon[i];
    const Eigen::Vector2d& b = part.polygon[(i + 1) % n];
    if (std::optional<double> t = IntersectSegment(o, d, a, b)) {
      const Eigen::Vector2d edge = b - a;
      hits.Add({*t, Eigen::Vector2d(edge.y(), -edge.x()).normalized()});  // outward for CCW
    }
  }
  std::sort(hits.hits.begin(), hits.hits.begin() + hits.count,
            [](const Hit2& x, const Hit2& y) { return x.distance < y.distance; });
  return hits;
}

}  // namespace

std::optional<double> IntersectSegment(const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                                       const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  // Solve o + t d = a + u (b - a) for t >= 0 and u in [0, 1].
  const Eigen::Vector2d e = b - a;
  const double denominator = d.x() * e.y() - d.y() * e.x();
  if (std::abs(denominator) < 1e-12) return std::nullopt;  // parallel
  const Eigen::Vector2d w = a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / denominator;
  const double u = (w.x() * d.y() - w.y() * d.x()) / denominator;
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::nullopt;
  return t;
}

Part Part::Disc(double x, double y, double r) {
  Part part;
  part.kind = Kind::kDisc;
  part.centre = {x, y};
  part.radius = r;
  return part;
}

Part Part::Rectangle(double cx, double cy, double sx, double sy) {
  Part part;
  part.kind = Kind::kPolygon;
  const double hx = sx / 2, hy = sy / 2;
  part.polygon = {{cx - hx, cy - hy}, {cx + hx, cy - hy}, {cx + hx, cy + hy}, {cx - hx, cy + hy}};
  return part;
}

double Part::Reach() const {
  if (kind == Kind::kDisc) return centre.norm() + radius;
  double reach = 0.0;
  for (const Eigen::Vector2d& v : polygon) reach = std::max(reach, v.norm());
  return reach;
}

bool PartContains(const Part& part, const Eigen::Vector2d& p) {
  if (part.kind == Part::Kind::kDisc) return (p - part.centre).squaredNorm() <= part.radius * part.radius;
  bool inside = false;  // even-odd rule
  const std::size_t n = part.polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = part.polygon[i];
    const Eigen::Vector2d& b = part.polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

std::optional<Hit2> IntersectPart(const Part& part, const Eigen::Vector2d& origin,
                                  const Eigen::Vector2d& direction, double max_distance) {
  for (const Hit2& hit : CrossingsOf(part, origin, direction)) {
    if (hit.distance > max_distance) break;
    // The first crossing whose normal faces the ray is where it enters.
    if (hit.normal.dot(direction) < 0) return hit;
  }
  return std::nullopt;
}

std::optional<Hit3> IntersectPrism(const Part& part, double z_min, double z_max,
                                   const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                   double max_distance) {
  std::optional<Hit3> best;
  auto consider = [&](const Hit3& hit) {
    if (hit.distance <= max_distance && (!best || hit.distance < best->distance)) best = hit;
  };
  const Eigen::Vector2d o2 = origin.head<2>(), d2 = direction.head<2>();
  for (const Hit2& side : CrossingsOf(part, o2, d2)) {
    if (side.normal.dot(d2) >= 0) continue;  // leaving, seen from inside: not visible
    const double z = origin.z() + side.distance * direction.z();
    if (z >= z_min && z <= z_max) {
      consider({side.distance, Eigen::Vector3d(side.normal.x(), side.normal.y(), 0.0), false});
      break;
    }
  }
  if (std::abs(direction.z()) > 1e-12) {
    for (double cap : {z_max, z_min}) {
      const double t = (cap - origin.z()) / direction.z();
      if (t < 0) continue;
      const bool top = cap == z_max;
      // A cap faces the ray only from its own side.
      if (top != (direction.z() < 0)) continue;
      const Eigen::Vector3d p = origin + t * direction;
      if (PartContains(part, p.head<2>())) consider({t, Eigen::Vector3d(0, 0, top ? 1.0 : -1.0), top});
    }
  }
  return best;
}

}  // namespace semap::sim
