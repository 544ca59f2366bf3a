#ifndef SEMAP_CORE_PERCEPTION_OWN_MOTION_H_
#define SEMAP_CORE_PERCEPTION_OWN_MOTION_H_

#include <cstddef>
#include <optional>

#include "core/mapping/distance_field.h"
#include "core/perception/tracker.h"

namespace semap {

// Whether a track is of a thing that moves on its own (a person, a pet, a robot), told
// from the laser alone. Two cues: the views wandered far (a walk), or what the robot sees
// now does not lie where the same track saw something a second before. A thing standing
// still shows the same surfaces from one view to the next, whatever the robot does; a
// walking person's legs are elsewhere a second later, even when the walk is short.
struct OwnMotionOptions {
  // Views whose centroids wandered farther than this from the first: a sofa seen from its
  // two ends wanders by a metre or so.
  double travel_m = 1.5;
  // A view is compared with what the track saw from lag_s to lag_s + window_s before it.
  // A walking person's stance leg stands still for half a stride, so a shorter lag can
  // find it in place; after a second both legs have moved by 0.6 m or more at a walking
  // pace. The window is short so that a person pacing up and down is not found again on
  // the steps it took a while ago.
  double lag_s = 1.0;
  double window_s = 1.0;
  // A point this close to one seen then lies on a surface seen then.
  double same_surface_m = 0.1;
  // Points this close to the static map's occupied cells are its walls (novelty detection
  // takes them in with a thing beside them) and stand still whatever the thing does.
  double wall_clearance_m = 0.1;
  // The thing moved when, over the views compared, less than this share of their points
  // lay on surfaces seen a lag before.
  double max_still_share = 0.3;
  // Fewer views compared than this say nothing: a thing glimpsed is not judged.
  std::size_t min_views_compared = 4;
};

// The mean share of a view's points (clear of the walls) within same_surface_m of what the
// track saw lag_s to lag_s + window_s before; none when fewer than min_views_compared views
// had both.
std::optional<double> StillShare(const Track& track, const DistanceField& static_map, const OwnMotionOptions& options);

// How far the track's views wandered: the largest distance of a view's centroid from the
// first view's. A thing standing still wanders by what the robot sees of it from each
// side; one that walks, by metres.
double TrackTravel(const Track& track);

// Either cue: the track wandered farther than travel_m, or its still share is below
// max_still_share.
bool MovesOnItsOwn(const Track& track, const DistanceField& static_map, const OwnMotionOptions& options);

}  // namespace semap

#endif  // SEMAP_CORE_PERCEPTION_OWN_MOTION_H_
