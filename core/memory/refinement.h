#ifndef SEMAP_CORE_MEMORY_REFINEMENT_H_
#define SEMAP_CORE_MEMORY_REFINEMENT_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/memory/object.h"

namespace semap {

// Refining with hindsight (thesis 6.5's off-line direction): going over a site's objects
// with what the on-line step could not know when it decided, because it came later.
// - A thing is in one place at a time, and things are moved between a robot's tours, not
//   during them: an object whose observations of one session lie in places farther apart
//   than `apart_m` holds two things. It is split there (SPLIT), the parts of any union
//   model the learner made across them taken apart again, and the two are held apart from
//   then on: they never merge, and the learner never links their models.
// - A thing whose last sighting came before another was first seen, that left its place
//   (seen gone, or the other first appeared where it stood), and that the other is most
//   like both ways, clearly ahead of either's next choice, is that thing moved (MERGED):
//   by then both objects have been seen from more sides than when the on-line step met
//   the first view after the move. Two objects seen in one session at different places
//   are never joined.
// Objects keep their ids and names by the object memory's rule (a split keeps the id
// where most observations are; a merge keeps the named, else older, id).
struct RefineOptions {
  // Farther apart than this in one session: two things. A track's footprint middle moves
  // with the side seen (a sofa's is up to a metre from its middle), so this is well above
  // ObjectMemory's near distance.
  double apart_m = 1.5;
  // Observations of an object within this of each other stand at one place (its near
  // distance: where most things that stay put are seen again).
  double same_place_m = 0.75;
  // A moved thing's two objects: the likeness of their whole models, and how many times
  // the next choice on either side it must be. The on-line gone-ahead bars: fewer
  // alternatives are left (only objects whose lives do not overlap, each other's best),
  // but on the house's days, where laser views of one thing and of another are about as
  // alike, 0.2 and twice made 11 joins in 5 seeds of 8 days, 7 of them wrong; 0.3 and
  // three times made one, right (docs/results.md).
  double join_likeness = 0.3;
  double join_ratio = 3.0;
  std::size_t most_compared = 50;  // objects weighed against each object in a join round
  std::size_t max_rounds = 8;      // of joins: each may make new mutual best pairs
};

// Two objects that may be one thing moved, as a refinement weighs them: `before` left its
// place before `after` was first seen, and they were never seen apart in one session.
struct MayBeMoved {
  ObjectId before = 0, after = 0;
  double likeness = 0.0;  // of their whole models
};

// What a refinement did.
struct RefineResult {
  std::size_t observations = 0;      // the observations weighed (every part of every model)
  std::size_t objects_split = 0;     // objects found to hold two things or more
  std::size_t parts_split_off = 0;   // new objects made of them
  std::size_t models_taken_apart = 0;  // union models whose parts went to two objects
  std::size_t merges = 0;            // pairs of objects found to be one thing moved
  std::size_t links_cut = 0;         // learner edges between objects now held apart
  std::vector<ObjectEvent> events;
  // Observations now in another object than before (splits; merges follow lineage).
  struct Moved {
    std::string session_id;
    uint64_t track_id = 0;
    ObjectId to = 0;
  };
  std::vector<Moved> moved;
};

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_REFINEMENT_H_
