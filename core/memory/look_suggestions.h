#ifndef SEMAP_CORE_MEMORY_LOOK_SUGGESTIONS_H_
#define SEMAP_CORE_MEMORY_LOOK_SUGGESTIONS_H_

#include <cstddef>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/pose2.h"
#include "core/mapping/free_space.h"
#include "core/mapping/occupancy_grid.h"
#include "core/memory/object_memory.h"

namespace semap {

// Looking again (active perception, the thesis's first next step, 6.5): which objects'
// identity is least settled, and a route around each that would settle it.
//
// A laser model is one-sided: the tour sees a thing from the corridor, and after a move
// and a turn it shows a side no model holds, so a moved thing's own object is rarely the
// most alike. Against models seen from every side the same descriptors recognise a 1 m
// partial view far more often (docs/results.md, issue 27). So the objects worth a look
// are those that may be another (a thing that appeared after an object was seen gone,
// one very like another object), and those seen from few sides; the route goes round
// the thing at sensing distance over the sides not yet seen, through the static map's
// known free space, kept clear of what the map holds occupied and of the thing itself
// (other objects are not structure: a robot's own obstacle avoidance goes round them).

enum class LookReason {
  kMayBeGoneThing,  // it appeared after an object was seen gone from its place, and is like it
  kAlikeAnother,    // another object is as alike as one thing seen twice
  kPartlySeen,      // seen from few sides where it stands
};
const char* LookReasonName(LookReason reason);

struct LookOptions {
  // Seen from at least this share of the sides (view_coverage.h) where it stands: as
  // seen as one tour and a look can make it (a thing against a wall shows half its sides).
  double settled_share = 0.5;
  // Another object this alike (likeness, ObjectMemory::Match) may be the same thing: as
  // alike as the join policy's gone_ahead_likeness, a likeness one thing seen twice often
  // has and two things seldom (docs/results.md).
  double alike_likeness = 0.3;
  std::size_t gone_candidates = 3;  // of each gone object, its most alike that appeared since
  // How much each reason weighs in the ranking: a moved thing lost is where-is wrong, a
  // duplicate is two answers, a side unseen is a risk (weighted by the share unseen).
  double gone_weight = 3.0;
  double alike_weight = 2.0;
  double unseen_weight = 1.0;
  // What a metre of the way to a thing costs against its worth: ten metres weigh as much
  // as a thing wholly unseen from the other sides.
  double metre_weight = 0.1;
  // How far from the thing's middle the route goes round: near enough that its outline
  // fills a good share of the scan (the thesis's approach-and-circle went round at 1 m),
  // far enough to keep clear of it. Tried at radius, then radius -+ step, ...
  double look_radius_m = 1.2;
  double radius_step_m = 0.3;
  int radius_tries = 3;
  double around_step_rad = 0.17;   // points of an arc, about 10 degrees apart
  double object_clearance_m = 0.6;  // a route keeps this far from the middle of the thing it looks at
  // Each look planned costs a search of the map's free space: at most this many are
  // tried per look asked for (the others are unreachable, or hemmed in).
  std::size_t attempts_per_look = 2;
  double start_search_m = 1.0;     // how far from the robot a drivable start is looked for
  // Routes are planned within a square of this half side round the robot, and only things
  // whose circle lies inside it are looked at: a call costs the robot's surroundings (a
  // 30 m square, 360 000 cells at 5 cm; a day's budget of half the house's tour is 24 m),
  // and other things wait for a robot that passes near them.
  double reach_m = 15.0;
  // Objects whose likeness to the others is computed per call, the most recently seen
  // first, and as many objects seen gone: bounds the call's cost on a site of 10^4 objects.
  std::size_t most_compared = 500;
  FreeSpace::Options free_space;
};

struct LookSuggestion {
  ObjectId object = 0;
  std::vector<LookReason> reasons;
  ObjectId related = 0;         // the gone object it may be, or the object it is alike
  double related_likeness = 0.0;
  ViewSectors seen_from = 0;
  double priority = 0.0;
  std::vector<Pose2> route;     // map frame: the approach, then round the thing
  double approach_m = 0.0;      // from the previous route's end (the first: from the robot)
  double look_m = 0.0;          // round the thing
  std::string why;              // the reasons in words
};

// At most `limit` looks, each route starting where the previous ended (the first at
// `from`), each the most worth it of the rest from there (its priority, less
// metre_weight a metre of the way), so a robot can drive them in order and stop when its
// budget is spent. Objects no route reaches, or farther than reach_m, are left out.
// FAILED_PRECONDITION when the map is empty or `from` is not near its known free space;
// `from` must be within FrameLimits' coordinates (the server checks).
absl::StatusOr<std::vector<LookSuggestion>> SuggestLooks(const ObjectMemory& objects, const OccupancyGrid& grid,
                                                         const Pose2& from, std::size_t limit,
                                                         const LookOptions& options);

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_LOOK_SUGGESTIONS_H_
