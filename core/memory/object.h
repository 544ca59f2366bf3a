#ifndef SEMAP_CORE_MEMORY_OBJECT_H_
#define SEMAP_CORE_MEMORY_OBJECT_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/learning/cluster_memory.h"
#include "core/memory/view_coverage.h"

namespace semap {

using ObjectId = uint64_t;

// One learned observation of an object: where its track's footprint lay (map frame) at
// its last views, and when.
struct ObjectSighting {
  ObjectId object = 0;
  std::string session_id;
  uint64_t track_id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double robot_time = 0.0;  // the robot's clock at the track's last view
  double seen_at = 0.0;     // server clock, Unix seconds
  double score = 0.0;       // recognition score: inclusion in the object's clusters, [0, 1]
  bool moved = false;       // farther than ObjectMemory::Options::moved_distance_m from the last place
  ViewSectors seen_from = 0;  // the sides the track's views were taken from (not stored)
  Standing standing;  // its heights and what it stood on, where a camera saw it
};

// Sightings grouped within a radius: where an object usually is.
struct UsualPlace {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // mean of its sightings
  uint32_t count = 0;
  double last_seen = 0.0;
};

// An object as people and planners see it: a stable id, a name, where it has been. It
// owns models of the learner (never clusters: see ObjectMemory), and keeps its id, name
// and history whatever the learner does to them.
struct LearnedObject {
  ObjectId id = 0;
  std::string label;  // empty when not named
  double labelled_at = 0.0;
  double created_at = 0.0;
  ObjectId merged_into = 0;  // 0 while it exists; else the object it became part of
  ObjectId split_from = 0;   // the object it was split from, if it was
  std::set<ModelId> models;
  uint64_t sighting_count = 0;
  std::optional<ObjectSighting> last;   // the latest sighting
  std::deque<ObjectSighting> recent;    // newest first, at most Options::recent_sightings
  std::vector<UsualPlace> places;       // at most Options::max_places
  // Server clock when scans found its last place empty (core/memory/absence.h); 0 while
  // it is not known to be gone. Its next sighting clears it.
  double seen_gone_at = 0.0;
  // Its track moved on its own (a person, a robot): being away from where it was last
  // seen is what it does, not evidence that someone moved it, so it is never counted gone.
  bool moves_on_its_own = false;
  // The sides it has been seen from where it stands now (since it last moved): where a
  // look around it would complete its model.
  ViewSectors seen_from = 0;

  bool alive() const { return merged_into == 0; }
};

// What changed in the object memory, for the events watchers receive.
struct ObjectEvent {
  enum class Kind { kNew, kMoved, kLabelled, kMerged, kSplit, kForgotten };
  Kind kind = Kind::kNew;
  ObjectId object = 0;
  std::vector<ObjectId> related;  // merged: the objects merged into it; split: the one it came from
  double at = 0.0;                // server clock
};

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_OBJECT_H_
