#ifndef SEMAP_CORE_RGBD_PEOPLE_SPLIT_H_
#define SEMAP_CORE_RGBD_PEOPLE_SPLIT_H_

#include <vector>

#include <Eigen/Core>

#include "core/rgbd/coloured_cloud.h"

namespace semap {

// People who walk side by side touch, and Euclidean clustering makes one view of them at
// any tolerance (in PCL's five_people.pcd two of them touch at the shoulder). A view wide
// and tall enough to hold several is cut where its height profile, along its widest
// horizontal direction, dips between two heads: PCL's people detection splits at heads
// too (HeadBasedSubclustering), but assumes a camera-frame cloud with y down; ours is in
// any frame with its up given.
struct PeopleSplitOptions {
  double min_height_m = 1.2;  // a head stands at least this high above the floor
  double min_width_m = 0.7;   // a narrower view holds one person at most
  double bin_m = 0.05;        // the height profile's step
  double min_dip_m = 0.15;    // between two heads the outline drops this much (a neck, shoulders)
  double min_head_separation_m = 0.3;
};

// The view, cut at the dips between its heads (itself alone if it has one or none).
// `floor` is the floor plane (n.p + d = 0, n up), from which heights are measured.
std::vector<ColouredCloud> SplitAtHeads(const ColouredCloud& view, const Eigen::Vector3f& up,
                                        const Eigen::Vector4f& floor, const PeopleSplitOptions& options);

}  // namespace semap

#endif  // SEMAP_CORE_RGBD_PEOPLE_SPLIT_H_
