#include "core/geometry/pose2.h"

#include <cmath>
#include <numbers>

namespace semap {

Pose2 Pose2::operator*(const Pose2& b_from_c) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * b_from_c.x - s * b_from_c.y, y + s * b_from_c.x + c * b_from_c.y,
          NormaliseAngle(theta + b_from_c.theta)};
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-c * x - s * y, s * x - c * y, NormaliseAngle(-theta)};
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& point_in_b) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * point_in_b.x() - s * point_in_b.y(), y + s * point_in_b.x() + c * point_in_b.y()};
}

double NormaliseAngle(double radians) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(radians, kTwoPi);
  if (wrapped <= -std::numbers::pi) wrapped += kTwoPi;
  if (wrapped > std::numbers::pi) wrapped -= kTwoPi;
  return wrapped;
}

}  // namespace semap
