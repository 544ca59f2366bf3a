#ifndef SEMAP_CORE_LOCALISATION_SCAN_MATCHER_H_
#define SEMAP_CORE_LOCALISATION_SCAN_MATCHER_H_

#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"
#include "core/mapping/distance_field.h"

namespace semap {

// Scan-to-map matching by Gauss-Newton on the map's distance field (as Hector SLAM and
// Cartographer's ceres matcher descend a smoothed map): the robot pose that brings the
// scan's endpoints onto the walls, held near a predicted pose by a prior whose weight is
// the prediction's information. Unlike scoring random hypotheses, it converges to the
// floor of the basin, so errors shrink from frame to frame instead of wandering; along a
// direction the walls do not constrain (a corridor), the prior keeps the prediction.
class ScanMatcher {
 public:
  struct Options {
    int iterations = 12;
    // The endpoints' distance to the wall is measured with this sigma: the likelihood
    // field's width.
    double sigma_m = 0.05;
    // Robust weighting (Cauchy): an endpoint d from the map counts 1 / (1 + (d/cauchy_m)^2),
    // and beyond `outlier_m` (a person, a moved chair) not at all. Its pull falls as it
    // lies further off, so the true pose stays a minimum of its own when a moved thing
    // stands where the map holds another; with Huber weights (a pull that never falls) an
    // armchair put where a box had been drew the robot 0.2 m onto it (semap-eval
    // localisation, office, SICK, seed 5: 0.79 of frames within 10 cm and 2 degrees;
    // Cauchy with the thinning of Localiser::Options::matched_voxel_m, 0.98).
    double cauchy_m = 0.05;
    double outlier_m = 0.25;
    double converged_m = 1e-4;  // a step this small ends the iterations
    double converged_rad = 1e-5;
  };

  struct Result {
    Pose2 robot_in_map;
    int inliers = 0;  // endpoints within outlier_m of the map at the result
    // What the scan alone says about the pose (x, y, theta), without the prior: the last
    // iteration's weighted normal matrix.
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  };

  explicit ScanMatcher(const Options& options) : options_(options) {}

  // `robot_points` are endpoints in the robot frame; `prior_information` (x, y, theta)
  // weighs the distance from `predicted`. The descent starts at `initial` (a sampled
  // search may have found the basin already); the prior stays on the prediction, so that
  // what the walls do not constrain keeps to the odometry and cannot wander.
  Result Match(const std::vector<Eigen::Vector2d>& robot_points, const Pose2& initial, const Pose2& predicted,
               const Eigen::Matrix3d& prior_information, const DistanceField& field) const;
  Result Match(const std::vector<Eigen::Vector2d>& robot_points, const Pose2& predicted,
               const Eigen::Matrix3d& prior_information, const DistanceField& field) const {
    return Match(robot_points, predicted, predicted, prior_information, field);
  }

 private:
  Options options_;
};

}  // namespace semap

#endif  // SEMAP_CORE_LOCALISATION_SCAN_MATCHER_H_
