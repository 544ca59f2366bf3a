#include "core/memory/join_policy.h"

namespace semap {

JoinDecision DecideJoin(const std::vector<JoinCandidate>& candidates, bool moving, const JoinOptions& options) {
  // Most things stay where they were: an object seen here before needs far less likeness
  // than one that would have to have moved here. But objects are moved into the places
  // of others: one clearly alike elsewhere beats one only a little alike here.
  const JoinCandidate* near = nullptr;   // the most alike seen here, a little alike
  const JoinCandidate* clear = nullptr;  // the most alike anywhere, clearly alike
  for (const JoinCandidate& candidate : candidates) {
    if (candidate.likeness < options.join_likeness_near) break;
    if (candidate.where_it_was && candidate.likeness >= options.join_likeness) {
      return {candidate.object, JoinRule::kHereAndAlike};
    }
    if (!clear && candidate.likeness >= options.join_likeness) clear = &candidate;
    if (!near && candidate.where_it_was) near = &candidate;
  }
  if (clear) return {clear->object, JoinRule::kAlike};
  if (near) return {near->object, JoinRule::kNear};
  if (moving) return {};
  for (const JoinCandidate& candidate : candidates) {
    if (candidate.likeness < options.join_likeness_missing) break;
    if (candidate.missing) return {candidate.object, JoinRule::kGone};
  }
  // Decided against the alternatives, not an absolute bar: a thing seen gone from its
  // place that the observation is far more like than anything else is the one carried.
  if (!candidates.empty() && candidates.front().missing &&
      ClearlyAhead(candidates.front().likeness, candidates.size() > 1 ? candidates[1].likeness : 0.0, options)) {
    return {candidates.front().object, JoinRule::kGoneAhead};
  }
  return {};
}

bool ClearlyAhead(double best, double next, const JoinOptions& options) {
  return best >= options.gone_ahead_likeness && best >= options.gone_ahead_ratio * next;
}

const char* JoinRuleName(JoinRule rule) {
  switch (rule) {
    case JoinRule::kNone: return "";
    case JoinRule::kHereAndAlike: return "here_and_alike";
    case JoinRule::kAlike: return "alike";
    case JoinRule::kNear: return "near";
    case JoinRule::kGone: return "gone";
    case JoinRule::kGoneAhead: return "gone_ahead";
    case JoinRule::kLearnerLink: return "learner_link";
    case JoinRule::kIncluded: return "included";
    case JoinRule::kReplaced: return "replaced";
    case JoinRule::kNew: return "new";
  }
  return "";
}

}  // namespace semap
