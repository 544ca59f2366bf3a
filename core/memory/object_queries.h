#ifndef SEMAP_CORE_MEMORY_OBJECT_QUERIES_H_
#define SEMAP_CORE_MEMORY_OBJECT_QUERIES_H_

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/memory/object_memory.h"

namespace semap {

// Which objects ListObjects wants.
struct ObjectFilter {
  enum class Labels { kAny, kLabelled, kUnlabelled };
  Labels labels = Labels::kAny;
  // Only objects last seen inside this axis-aligned box (map frame), when set.
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> region;
  double seen_since = 0.0;  // server clock; 0: any time
  // Things that move on their own (LearnedObject::moves_on_its_own): people are not
  // objects to find, and a fifth of the observations of a house are of its walker.
  bool include_moving = false;
};

struct ObjectPage {
  std::vector<const LearnedObject*> objects;
  ObjectId next_after = 0;  // pass as `after` for the next page; 0 on the last one
};

// The live objects that pass the filter, with ids above `after`, in id order, at most
// `limit`.
ObjectPage ListObjects(const ObjectMemory& memory, const ObjectFilter& filter, ObjectId after, std::size_t limit);

// Live objects last seen within `radius` of `point`, nearest first, at most `limit`;
// things that move on their own only when `include_moving`.
std::vector<const LearnedObject*> ObjectsNear(const ObjectMemory& memory, const Eigen::Vector2d& point,
                                              double radius, std::size_t limit, bool include_moving = false);

struct RankedPlace {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double last_seen = 0.0;
  double confidence = 0.0;
  uint32_t sightings = 0;
  bool last_place = false;
  bool seen_gone = false;  // the last place, since looked at and found empty
};

// Where an object is likely to be `now`: where it was last seen, then its other usual
// places by confidence (PlaceConfidence), at most `limit` in all. An object `seen_gone`
// (ObjectMemory::Missing) is not at its last place: that place keeps its rank, as what
// is known, with confidence 0.
std::vector<RankedPlace> RankPlaces(const LearnedObject& object, double now, std::size_t limit,
                                    const PlaceOptions& options, bool seen_gone = false);

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_OBJECT_QUERIES_H_
