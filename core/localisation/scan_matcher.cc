#include "core/localisation/scan_matcher.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace semap {

ScanMatcher::Result ScanMatcher::Match(const std::vector<Eigen::Vector2d>& robot_points, const Pose2& initial,
                                       const Pose2& predicted, const Eigen::Matrix3d& prior_information,
                                       const DistanceField& field) const {
  Result result{initial, 0};
  Eigen::Vector3d x(initial.x, initial.y, initial.theta);
  const double inverse_variance = 1.0 / (options_.sigma_m * options_.sigma_m);
  for (int iteration = 0; iteration < options_.iterations; ++iteration) {
    const double c = std::cos(x.z()), s = std::sin(x.z());
    Eigen::Matrix3d scan_information = Eigen::Matrix3d::Zero();
    Eigen::Vector3d offset(x.x() - predicted.x, x.y() - predicted.y, NormaliseAngle(x.z() - predicted.theta));
    Eigen::Vector3d b = prior_information * offset;
    int inliers = 0;
    for (const Eigen::Vector2d& p : robot_points) {
      const Eigen::Vector2d m(x.x() + c * p.x() - s * p.y(), x.y() + s * p.x() + c * p.y());
      Eigen::Vector2d gradient;
      const double d = field.Interpolated(m, &gradient);
      if (d > options_.outlier_m) continue;
      ++inliers;
      const double relative = d / options_.cauchy_m;
      const double weight = inverse_variance / (1.0 + relative * relative);
      // d(m)/d(theta) is the point turned a quarter about the robot.
      const Eigen::Vector3d jacobian(gradient.x(), gradient.y(),
                                     gradient.x() * (-s * p.x() - c * p.y()) + gradient.y() * (c * p.x() - s * p.y()));
      scan_information += weight * jacobian * jacobian.transpose();
      b += weight * d * jacobian;
    }
    result.inliers = inliers;
    result.information = scan_information;
    const Eigen::Matrix3d h = prior_information + scan_information;
    const Eigen::Vector3d step = h.ldlt().solve(-b);
    if (!step.allFinite()) break;
    x += step;
    x.z() = NormaliseAngle(x.z());
    if (step.head<2>().norm() < options_.converged_m && std::abs(step.z()) < options_.converged_rad) break;
  }
  result.robot_in_map = {x.x(), x.y(), x.z()};
  return result;
}

}  // namespace semap
