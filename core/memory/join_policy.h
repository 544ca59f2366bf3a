#ifndef SEMAP_CORE_MEMORY_JOIN_POLICY_H_
#define SEMAP_CORE_MEMORY_JOIN_POLICY_H_

#include <vector>

#include "core/memory/object.h"

namespace semap {

// Which part of the object memory's rule chose the object an observation ended in, so
// that each can be judged against the truth (semap-eval live) and a client can see why.
enum class JoinRule {
  kNone,         // the observation ended in no object
  kHereAndAlike, // seen where it was, and clearly alike
  kAlike,        // clearly alike, elsewhere
  kNear,         // seen where it was, a little alike
  kGone,         // alike enough to an object seen gone from its place
  kGoneAhead,    // most like an object seen gone, far ahead of the next candidate
  kLearnerLink,  // the learner's strongest link from it, strong enough
  kIncluded,     // wholly included in a model the learner keeps: that model's object
  kReplaced,     // took the place of, or was merged with, a model of the object
  kNew,          // matched none: a new object
};
const char* JoinRuleName(JoinRule rule);

// One live object an observation shares words with, as the join decision sees it.
struct JoinCandidate {
  ObjectId object = 0;
  double likeness = 0.0;      // ObjectMemory::Match::likeness
  bool where_it_was = false;  // seen where the object was last or usually seen, not seen gone since
  bool missing = false;       // the object has been seen gone from its last place
};

struct JoinOptions {
  double join_likeness = 0.5;          // clearly alike: joins anywhere
  double join_likeness_near = 0.05;    // a little alike: joins where the object was
  double join_likeness_missing = 0.5;  // joins an object seen gone from its place
  // An object seen gone that is the observation's most alike candidate, at least this
  // alike and `gone_ahead_ratio` times as alike as the next one, joins too.
  double gone_ahead_likeness = 0.3;
  double gone_ahead_ratio = 3.0;
};

struct JoinDecision {
  ObjectId object = 0;  // 0: none of them
  JoinRule rule = JoinRule::kNone;
};

// The object memory's join decision for a new observation (object_memory.h gives the
// rule in words): a pure function of the candidates, best first by likeness (every one
// down to the lower of join_likeness_near and join_likeness_missing), and of
// whether the observation's track moved on its own (no object gone from its place is a
// thing that moves itself).
JoinDecision DecideJoin(const std::vector<JoinCandidate>& candidates, bool moving, const JoinOptions& options);

// Whether the best of some likenesses (best first) stands clearly ahead of the rest: at
// least gone_ahead_likeness, and gone_ahead_ratio times the next one (if any). Where
// one thing has left its place and one alike has appeared, that is the choice, though
// the likeness alone is below what would join anything anywhere.
bool ClearlyAhead(double best, double next, const JoinOptions& options);

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_JOIN_POLICY_H_
