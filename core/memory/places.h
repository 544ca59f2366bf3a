#ifndef SEMAP_CORE_MEMORY_PLACES_H_
#define SEMAP_CORE_MEMORY_PLACES_H_

#include <cstddef>
#include <vector>

#include "core/memory/object.h"

namespace semap {

struct PlaceOptions {
  double radius_m = 0.5;        // sightings this close to a place's mean join it
  std::size_t max_places = 16;  // per object; the least seen (then oldest) place goes first
  // The confidence that an object is still where it was seen halves every this long: how
  // long things stay put is a property of the building, and a day suits homes and offices.
  double half_life_s = 24 * 3600.0;
};

// Adds one sighting to an object's usual places: it joins the nearest place within the
// radius (whose mean moves towards it), or starts one.
void AddToPlaces(std::vector<UsualPlace>& places, const Eigen::Vector2d& position, double seen_at,
                 const PlaceOptions& options);
// Folds another object's places into these (a merge), as if their sightings had come here.
void MergePlaces(std::vector<UsualPlace>& into, const std::vector<UsualPlace>& from, const PlaceOptions& options);

// How much to believe the object is at a place now: the place's share of its sightings,
// times a recency that halves every half-life since the place was last seen. The last
// place has a share of 1: it is where the object was when it was last seen.
double PlaceConfidence(double share, double last_seen, double now, const PlaceOptions& options);

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_PLACES_H_
