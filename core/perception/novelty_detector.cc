#include "core/perception/novelty_detector.h"

namespace semap {

std::vector<PointCluster> NoveltyDetector::Detect(const DistanceField& static_map, const std::vector<Eigen::Vector2d>& endpoints,
                                                  const std::function<bool(const Eigen::Vector2d&)>& evidence) const {
  // Lines 1-9.
  std::vector<Eigen::Vector2d> outliers, inliers;
  for (const Eigen::Vector2d& l : endpoints) {
    const bool outlier = static_map.Distance(l) > options_.distance_threshold_m && (!evidence || evidence(l));
    (outlier ? outliers : inliers).push_back(l);
  }
  // Lines 10-23: the first cluster whose centre is within the radius takes the point and
  // its centre moves to the mean of its points.
  std::vector<PointCluster> clusters;
  const double r2 = options_.radius_m * options_.radius_m;
  for (const Eigen::Vector2d& pt : outliers) {
    bool clustered = false;
    for (PointCluster& c : clusters) {
      if ((pt - c.centre).squaredNorm() < r2) {
        c.points.push_back(pt);
        c.centre += (pt - c.centre) / static_cast<double>(c.points.size());
        clustered = true;
        break;
      }
    }
    if (!clustered) clusters.push_back({{pt}, pt});
  }
  // Lines 24-34.
  std::vector<PointCluster> kept;
  for (PointCluster& c : clusters) {
    if (c.points.size() < options_.min_outliers) continue;
    for (const Eigen::Vector2d& l : inliers) {
      if ((l - c.centre).squaredNorm() < r2) c.points.push_back(l);
    }
    if (c.points.size() >= options_.size_threshold) kept.push_back(std::move(c));
  }
  return kept;
}

}  // namespace semap
