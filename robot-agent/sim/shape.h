#ifndef SEMAP_ROBOT_AGENT_SIM_SHAPE_H_
#define SEMAP_ROBOT_AGENT_SIM_SHAPE_H_

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace semap::sim {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

// How a surface answers the laser: dark and shiny surfaces lose returns and scatter the
// ones they keep (thesis 4.4 and 5.4.1: black armchair, screen, metal fan, luggage).
struct LaserSurface {
  double dropout = 0.0;         // probability that a beam hitting it returns nothing
  double extra_noise_m = 0.0;   // added to the sensor's own range noise (standard deviation)
};

// A footprint part in the object's frame: a disc or a convex or concave simple polygon.
struct Part {
  enum class Kind { kDisc, kPolygon };
  Kind kind = Kind::kDisc;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // disc
  double radius = 0.0;                               // disc
  std::vector<Eigen::Vector2d> polygon;              // counter-clockwise vertices

  static Part Disc(double x, double y, double r);
  static Part Rectangle(double cx, double cy, double sx, double sy);
  // Distance from the origin of the object frame to the farthest point of the part.
  double Reach() const;
};

// A slab of an object between two heights: everything in it has the same footprint (the
// parts) and the same look. The laser plane at height h sees the bands holding h; the
// camera sees every band as a vertical prism with a top and a bottom.
struct Band {
  double z_min = 0.0;
  double z_max = 0.0;
  std::vector<Part> parts;
  Rgb side_colour;
  Rgb top_colour;
  LaserSurface surface;
};

// A 2D ray hit: distance along the ray and the outward normal there.
struct Hit2 {
  double distance = 0.0;
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();
};

// Where the 2D ray o + t d (t >= 0) crosses the segment a-b, as t; d need not be unit.
std::optional<double> IntersectSegment(const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                                       const Eigen::Vector2d& a, const Eigen::Vector2d& b);

// Nearest entry of the 2D ray (origin, unit direction) into the part, within max_distance.
std::optional<Hit2> IntersectPart(const Part& part, const Eigen::Vector2d& origin,
                                  const Eigen::Vector2d& direction, double max_distance);

// A 3D ray hit on a band's prism: distance along the (unit) ray, and whether it hit a side
// (normal horizontal) or a cap.
struct Hit3 {
  double distance = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  bool on_top = false;
};

// Nearest hit of the 3D ray with the vertical prism of `part` between z_min and z_max.
std::optional<Hit3> IntersectPrism(const Part& part, double z_min, double z_max,
                                   const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                   double max_distance);

bool PartContains(const Part& part, const Eigen::Vector2d& p);

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_SHAPE_H_
