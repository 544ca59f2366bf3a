#ifndef SEMAP_CORE_PERCEPTION_NOVELTY_DETECTOR_H_
#define SEMAP_CORE_PERCEPTION_NOVELTY_DETECTOR_H_

#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "core/mapping/distance_field.h"

namespace semap {

// Map-frame points of one detected thing.
struct PointCluster {
  std::vector<Eigen::Vector2d> points;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
};

// Novelty detection, thesis Algorithm 1 (3.4.3): laser endpoints far from every occupied
// cell of the static map are outliers; outliers are clustered greedily around running
// centres; inliers within the radius of a centre join its cluster (without moving the
// centre), so that an object standing by a wall keeps its border; small clusters go, and
// so do clusters that are mostly border.
class NoveltyDetector {
 public:
  struct Options {
    double distance_threshold_m = 0.20;  // thesis 3.4.3
    double radius_m = 0.5;               // thesis 3.4.3: objects are under 1 m wide
    std::size_t size_threshold = 5;      // thesis 3.4.3: thin objects seen close
    // ...of which at least this many must be outliers: the thesis adds inliers to a
    // cluster for the border of an object by a wall, not to make one. One or two endpoints
    // at the end of an office partition, whose cell beams passing the end had seen free,
    // gathered the partition's own face and made a track of 23 views in a session where
    // nothing moved (semap-eval localisation, office, Hokuyo, seed 5).
    std::size_t min_outliers = 3;
  };

  explicit NoveltyDetector(const Options& options) : options_(options) {}

  // `evidence(point)` says whether a far endpoint may count as an outlier (the pipeline:
  // it lies on a cell the static map has seen free); one that may not is an inlier.
  std::vector<PointCluster> Detect(const DistanceField& static_map, const std::vector<Eigen::Vector2d>& endpoints,
                                   const std::function<bool(const Eigen::Vector2d&)>& evidence = nullptr) const;

 private:
  Options options_;
};

}  // namespace semap

#endif  // SEMAP_CORE_PERCEPTION_NOVELTY_DETECTOR_H_
