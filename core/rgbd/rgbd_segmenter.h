#ifndef SEMAP_CORE_RGBD_RGBD_SEGMENTER_H_
#define SEMAP_CORE_RGBD_RGBD_SEGMENTER_H_

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/rgbd/coloured_cloud.h"

namespace semap {

// RGB-D object segmentation (thesis 3.3.2): the floor (the largest horizontal plane) and
// the walls (large vertical planes, or what the static map says is structure) are
// removed and what is left is split into Euclidean clusters, each one object view.
// PCL does the work (voxel grid, RANSAC planes, Euclidean clustering) inside the .cc.
class RgbdSegmenter {
 public:
  struct Options {
    double voxel_m = 0.01;               // one point per cubic centimetre
    double plane_distance_m = 0.02;      // RANSAC inlier distance (Kinect depth noise at 3 m)
    int plane_iterations = 200;
    double floor_max_tilt_deg = 15.0;    // the floor's normal within this of `up`
    std::size_t floor_min_points = 300;  // fewer: no floor in view, nothing is removed
    double floor_clearance_m = 0.02;     // points this close above the floor (or below) go too
    double wall_max_tilt_deg = 10.0;     // a wall's normal within this of horizontal
    double wall_min_length_m = 1.0;      // a vertical plane at least this long is a wall,
    double wall_max_gap_m = 0.1;         // with no gap wider than this along it
    std::size_t wall_min_points = 300;
    // Points this near a wall's plane, on either side, go with it: the Kinect's depth
    // noise is 2.3 cm at 3.5 m (sigma = 1.9 mm z^2), so a wall seen far away is a slab.
    double wall_clearance_m = 0.06;
    int max_walls = 4;
    // Euclidean clusters: 8 cm, as the thesis author's code, which joins a chair's legs
    // to its seat across the underside the camera does not see. 10000 points (his bound)
    // is 1 m^2 of surface at 1 cm voxels, less than a person or an armchair 1.5 m away.
    double cluster_tolerance_m = 0.08;
    // At least this many points make a view (the author's 100 let a chair's lone back
    // leg, 0.3 m of 2 cm, be an object); a smaller cluster joins the view whose footprint
    // on the floor, widened by the cluster tolerance, holds its centre, else it is dropped.
    std::size_t min_cluster_points = 150;
    std::size_t min_part_points = 20;
    std::size_t max_cluster_points = 25000;
  };

  // What the static map says: true where (x, y) of the cloud's frame is structure.
  using StructureTest = std::function<bool(const Eigen::Vector3f&)>;

  struct Result {
    std::optional<Eigen::Vector4f> floor;  // n.p + d = 0, n pointing up
    std::size_t floor_points = 0;          // voxels removed as floor
    int walls = 0;                         // vertical planes removed
    std::size_t structure_points = 0;      // voxels the structure test removed
    std::vector<ColouredCloud> views;      // largest first
  };

  explicit RgbdSegmenter(const Options& options) : options_(options) {}

  // `cloud` in any frame whose upward direction is `up` (the robot frame: +z).
  Result Segment(const ColouredCloud& cloud, const Eigen::Vector3f& up = Eigen::Vector3f::UnitZ(),
                 const StructureTest& is_structure = nullptr) const;

  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace semap

#endif  // SEMAP_CORE_RGBD_RGBD_SEGMENTER_H_
