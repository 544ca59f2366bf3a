#include "core/localisation/robot_pose_check.h"

#include <algorithm>
#include <cmath>

#include "core/localisation/localiser.h"
#include "core/sensors/scan_points.h"

namespace semap {

double RobotPoseCheck::MeanLikelihood(const std::vector<Eigen::Vector2d>& robot_points, const Pose2& map_from_robot,
                                      const DistanceField& field) const {
  if (robot_points.empty()) return 0.0;
  double sum = 0.0;
  for (const Eigen::Vector2d& p : robot_points) sum += field.Likelihood(map_from_robot * p);
  return sum / static_cast<double>(robot_points.size());
}

std::vector<Pose2> RobotPoseCheck::Starts(const Pose2& pose) const {
  std::vector<Pose2> starts;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dt = -1; dt <= 1; ++dt) {
        starts.push_back({pose.x + dx * options_.search_step_m, pose.y + dy * options_.search_step_m,
                          NormaliseAngle(pose.theta + dt * options_.search_step_rad)});
      }
    }
  }
  // Nearest first: a fit within the tolerance ends the search.
  std::stable_sort(starts.begin(), starts.end(), [&](const Pose2& a, const Pose2& b) {
    auto steps = [&](const Pose2& s) {
      return std::abs(s.x - pose.x) / options_.search_step_m + std::abs(s.y - pose.y) / options_.search_step_m +
             std::abs(NormaliseAngle(s.theta - pose.theta)) / options_.search_step_rad;
    };
    return steps(a) < steps(b);
  });
  return starts;
}

bool RobotPoseCheck::WithinTolerance(const Pose2& a, const Pose2& b, const RobotMapPose& pose) const {
  const double tolerance_m = std::clamp(options_.tolerance_sigmas * pose.sigma_xy_m, options_.min_tolerance_m,
                                        options_.max_tolerance_m);
  const double tolerance_rad = std::clamp(options_.tolerance_sigmas * pose.sigma_theta_rad, options_.min_tolerance_rad,
                                          options_.max_tolerance_rad);
  return std::hypot(a.x - b.x, a.y - b.y) <= tolerance_m && std::abs(NormaliseAngle(a.theta - b.theta)) <= tolerance_rad;
}

RobotPoseVerdict RobotPoseCheck::Check(const LaserScan& scan, const RobotMapPose& pose,
                                       const DistanceField& field) const {
  const std::vector<Eigen::Vector2d> points = VoxelThinned(ScanEndpoints(scan, Pose2{}), options_.voxel_m);
  RobotPoseVerdict verdict;
  verdict.score = MeanLikelihood(points, pose.map_from_robot, field);
  verdict.scan_fits = pose.map_from_robot;
  verdict.fit_score = verdict.score;
  if (points.empty()) return verdict;  // no return to check: unchecked
  if (verdict.score >= options_.fits_score) {
    verdict.agreement = RobotPoseAgreement::kAgrees;
    return verdict;
  }
  const Eigen::Matrix3d prior = Eigen::Vector3d(1.0 / (options_.prior_sigma_m * options_.prior_sigma_m),
                                                1.0 / (options_.prior_sigma_m * options_.prior_sigma_m),
                                                1.0 / (options_.prior_sigma_rad * options_.prior_sigma_rad))
                                    .asDiagonal();
  // Where the walls leave the pose open (a corridor's length), a fit within the tolerance
  // of the robot's claim settles it for the claim; otherwise the best fit is where the
  // scan says the robot is.
  verdict.agreement = RobotPoseAgreement::kUnconfirmed;
  double best_score = options_.fits_score;
  for (const Pose2& start : Starts(pose.map_from_robot)) {
    const Pose2 matched = matcher_.Match(points, start, prior, field).robot_in_map;
    const double score = MeanLikelihood(points, matched, field);
    if (score < options_.fits_score) continue;
    if (WithinTolerance(matched, pose.map_from_robot, pose)) {
      verdict.agreement = RobotPoseAgreement::kAgrees;
      verdict.scan_fits = matched;
      verdict.fit_score = score;
      return verdict;
    }
    if (score >= best_score) {
      best_score = score;
      verdict.agreement = RobotPoseAgreement::kDisagrees;
      verdict.scan_fits = matched;
      verdict.fit_score = score;
    }
  }
  return verdict;
}

}  // namespace semap
