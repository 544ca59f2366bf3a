#ifndef SEMAP_CORE_GEOMETRY_POSE2_H_
#define SEMAP_CORE_GEOMETRY_POSE2_H_

#include <Eigen/Core>

namespace semap {

// A rigid transform of the plane (a robot or sensor pose): rotate by theta, then
// translate by (x, y). Read `a_from_b` as "the pose of frame b in frame a".
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // radians

  // The pose of frame c in frame a, given this = a_from_b and b_from_c.
  Pose2 operator*(const Pose2& b_from_c) const;
  Pose2 Inverse() const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& point_in_b) const;
  Eigen::Vector2d translation() const { return {x, y}; }
};

// Wraps an angle to (-pi, pi].
double NormaliseAngle(double radians);

}  // namespace semap

#endif  // SEMAP_CORE_GEOMETRY_POSE2_H_
