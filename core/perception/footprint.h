#ifndef SEMAP_CORE_PERCEPTION_FOOTPRINT_H_
#define SEMAP_CORE_PERCEPTION_FOOTPRINT_H_

#include <Eigen/Core>

#include "core/mapping/distance_field.h"
#include "core/perception/tracker.h"

namespace semap {

// Where a tracked thing stands, for its sighting: the middle of what the robot saw of it
// while it stood where it was last seen. A single view shows one face, a third of a metre
// in front of an armchair's centre; views from around it, each cell counted once, fill in
// its outline. The walls that novelty detection takes in with a thing beside them
// (Algorithm 1 adds the inliers within its radius) are left out.
struct FootprintOptions {
  // The views whose centroid lies within this of the last view's: the thing has not
  // moved since (a walking person's earlier views are elsewhere).
  double still_radius_m = 0.5;
  // Points this close to the static map's occupied cells are its walls.
  double wall_clearance_m = 0.1;
  // Points are counted once per cell of this size, so that the face seen longest does not
  // outweigh the others.
  double cell_m = 0.05;
};

// The footprint's centre in the map frame; the latest view's centroid when no point
// stands clear of the walls. `static_map` is the field of the map's occupied cells.
Eigen::Vector2d Footprint(const Track& track, const DistanceField& static_map, const FootprintOptions& options);

}  // namespace semap

#endif  // SEMAP_CORE_PERCEPTION_FOOTPRINT_H_
