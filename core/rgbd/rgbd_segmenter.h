#ifndef SEMAP_CORE_RGBD_RGBD_SEGMENTER_H_
#define SEMAP_CORE_RGBD_RGBD_SEGMENTER_H_

#include <cstddef>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/standing.h"
#include "core/rgbd/coloured_cloud.h"
#include "core/rgbd/people_split.h"

namespace semap {

// RGB-D object segmentation (thesis 3.3.2): the floor (the largest horizontal plane), the
// walls (large vertical planes, or what the static map says is structure) and the
// surfaces things stand on (tables: horizontal planes at a table's height) are removed,
// and what is left is split into Euclidean clusters, each one object view.
// PCL does the work (voxel grid, RANSAC planes, Euclidean clustering) inside the .cc.
class RgbdSegmenter {
 public:
  struct Options {
    // One point per 2 cm cube. At 1 cm the Euclidean clustering's neighbourhoods hold
    // 200 points and a frame facing a few objects took 50 ms (bench/rgbd); at 2 cm, 17.
    double voxel_m = 0.02;
    double plane_distance_m = 0.02;   // RANSAC inlier distance (Kinect depth noise at 3 m)
    int plane_iterations = 200;
    double floor_max_tilt_deg = 15.0;  // the floor's normal within this of `up`
    // Sizes are surface areas, counted in voxels (area / voxel_m^2), so that they mean
    // the same at any voxel size.
    double floor_min_area_m2 = 0.03;   // less: no floor in view, nothing is removed
    double floor_clearance_m = 0.02;   // points this close above the floor (or below) go too
    double wall_max_tilt_deg = 10.0;   // a wall's normal within this of horizontal
    double wall_min_length_m = 1.0;    // a vertical plane at least this long is a wall,
    double wall_max_gap_m = 0.1;       // with no gap wider than this along it,
    double wall_min_area_m2 = 0.03;    // and this much of it in view
    // Points this near a wall's plane, on either side, go with it: the Kinect's depth
    // noise is 2.3 cm at 3.5 m (sigma = 1.9 mm z^2), so a wall seen far away is a slab.
    double wall_clearance_m = 0.06;
    int max_walls = 4;
    // Euclidean clusters: 8 cm, as the thesis author's code, which joins a chair's legs
    // to its seat across the underside the camera does not see.
    double cluster_tolerance_m = 0.08;
    // A view has at least this much surface (the author's 100 points at 1 cm let a chair's
    // lone back leg, 0.3 m of 2 cm, be an object); a smaller part joins the view whose
    // footprint on the floor, widened by the cluster tolerance, holds its centre, else it
    // is dropped. At most 4 m^2: two people side by side near the camera, not a room.
    double min_view_area_m2 = 0.015;
    double min_part_area_m2 = 0.002;
    // On a support surface a view needs less: a mug 10 cm across shows about 0.012 m^2.
    double min_view_on_surface_area_m2 = 0.004;
    double max_view_area_m2 = 4.0;
    PeopleSplitOptions people;  // views of people side by side are cut between their heads
    // The floor is looked for only this near the frame's own level (up . p = 0), which is
    // then the floor even when none is in view: in the robot frame the camera's mount
    // puts the floor at z = 0, and a table that fills the image is no floor. Negative:
    // anywhere, the largest horizontal plane (a cloud in a camera's own frame).
    double floor_max_offset_m = -1.0;
    // Support surfaces: horizontal planes this high above the floor with this much of
    // them in view, removed like the floor so that what stands on them is a view of its
    // own. Tables, desks and counters stand 0.72-0.9 m high (the simulator's catalogue;
    // about 0.75 m in homes and offices); below the band are seats (0.42-0.45 m), part of
    // their chairs' views, above it a plant's crown.
    double surface_min_height_m = 0.5;
    double surface_max_height_m = 1.0;
    double surface_min_area_m2 = 0.15;
    double surface_clearance_m = 0.03;  // either side: a table top's face and its edge
    int max_surfaces = 2;
    // A view stands on a surface whose height its lowest point lies within this of (the
    // surface's clearance cut its foot off), over the surface's extent; on the floor when
    // its lowest point is this near the floor.
    double support_tolerance_m = 0.06;
    std::size_t Voxels(double area_m2) const {
      return static_cast<std::size_t>(std::ceil(area_m2 / (voxel_m * voxel_m)));
    }
  };

  // A horizontal surface things stand on: its height above the floor and its extent on
  // the floor (FloorAxes of `up`).
  struct Surface {
    float height_m = 0.0f;
    Eigen::Vector2f low = Eigen::Vector2f::Zero(), high = Eigen::Vector2f::Zero();
  };

  struct Result {
    std::optional<Eigen::Vector4f> floor;  // n.p + d = 0, n pointing up
    std::size_t floor_points = 0;          // voxels removed as floor
    int walls = 0;                         // vertical planes removed
    std::vector<Surface> surfaces;         // removed as supports, largest first
    // The level heights are measured from: the floor (found, or the frame's own level
    // when the floor's place is known), else the lowest point's level.
    Eigen::Vector4f ground = Eigen::Vector4f::Zero();
    bool ground_is_floor = false;
    std::vector<ColouredCloud> views;      // largest first
  };

  // Silences PCL's console (process-wide): a frame with no floor or wall in view is a
  // normal case, not an error for the server's log.
  explicit RgbdSegmenter(const Options& options);

  // `cloud` in any frame whose upward direction is `up` (the robot frame: +z).
  // What the static map holds as structure is the caller's to drop (the pipeline drops
  // views standing on the map's occupied cells).
  Result Segment(const ColouredCloud& cloud, const Eigen::Vector3f& up = Eigen::Vector3f::UnitZ()) const;

  // Where `view`, one of `result`'s views, stands (known: a view's heights always are).
  Standing StandingOf(const Result& result, const ColouredCloud& view,
                      const Eigen::Vector3f& up = Eigen::Vector3f::UnitZ()) const;

  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace semap

#endif  // SEMAP_CORE_RGBD_RGBD_SEGMENTER_H_
