// The join decision (core/memory/join_policy.h) as a pure function of the candidates.

#include "core/memory/join_policy.h"

#include <gtest/gtest.h>

namespace semap {
namespace {

JoinCandidate Candidate(ObjectId object, double likeness, bool where_it_was = false, bool missing = false) {
  return {object, likeness, where_it_was, missing};
}

TEST(JoinPolicy, NothingAlikeJoinsNothing) {
  EXPECT_EQ(DecideJoin({}, false, {}).object, 0u);
  EXPECT_EQ(DecideJoin({Candidate(1, 0.01, true)}, false, {}).object, 0u) << "below a little likeness";
}

TEST(JoinPolicy, ClearlyAlikeWhereItWasBeatsClearlyAlikeElsewhere) {
  const JoinDecision d = DecideJoin({Candidate(1, 0.8), Candidate(2, 0.6, true)}, false, {});
  EXPECT_EQ(d.object, 2u);
  EXPECT_EQ(d.rule, JoinRule::kHereAndAlike);
}

TEST(JoinPolicy, ClearlyAlikeElsewhereBeatsALittleAlikeHere) {
  const JoinDecision d = DecideJoin({Candidate(1, 0.7), Candidate(2, 0.1, true)}, false, {});
  EXPECT_EQ(d.object, 1u);
  EXPECT_EQ(d.rule, JoinRule::kAlike);
}

TEST(JoinPolicy, ALittleAlikeWhereItWasJoins) {
  const JoinDecision d = DecideJoin({Candidate(1, 0.3), Candidate(2, 0.1, true)}, false, {});
  EXPECT_EQ(d.object, 2u);
  EXPECT_EQ(d.rule, JoinRule::kNear);
}

TEST(JoinPolicy, AnObjectSeenGoneJoinsIfAlikeEnoughButNeverAThingThatMovesItself) {
  const std::vector<JoinCandidate> candidates = {Candidate(1, 0.3), Candidate(2, 0.25, false, true)};
  EXPECT_EQ(DecideJoin(candidates, false, {}).object, 0u) << "0.25 is not as alike as a gone object must be";
  JoinOptions lower;
  lower.join_likeness_missing = 0.2;
  const JoinDecision d = DecideJoin(candidates, false, lower);
  EXPECT_EQ(d.object, 2u);
  EXPECT_EQ(d.rule, JoinRule::kGone);
  EXPECT_EQ(DecideJoin(candidates, true, lower).object, 0u);
}

// Decided against the alternatives left: a gone object far ahead of every other candidate
// is the obvious choice, though under the bar a gone object needs where things cannot be
// told apart.
TEST(JoinPolicy, AGoneObjectFarAheadOfEveryOtherCandidateJoinsBelowTheBar) {
  const JoinOptions options;  // 0.5 for a gone object; ahead at 0.3 and three times
  const JoinDecision box = DecideJoin({Candidate(1, 0.45, false, true), Candidate(2, 0.13)}, false, options);
  EXPECT_EQ(box.object, 1u);
  EXPECT_EQ(box.rule, JoinRule::kGoneAhead);
  EXPECT_EQ(DecideJoin({Candidate(1, 0.35, false, true)}, false, options).object, 1u) << "nothing else is like it";
  EXPECT_EQ(DecideJoin({Candidate(1, 0.45, false, true), Candidate(2, 0.2)}, false, options).object, 0u)
      << "not three times as alike as the next";
  EXPECT_EQ(DecideJoin({Candidate(1, 0.25, false, true)}, false, options).object, 0u) << "too little alike";
  EXPECT_EQ(DecideJoin({Candidate(1, 0.45, false, true), Candidate(2, 0.1)}, true, options).object, 0u)
      << "a thing that moves itself is no gone object";
  EXPECT_EQ(DecideJoin({Candidate(2, 0.45), Candidate(1, 0.1, false, true)}, false, options).object, 0u)
      << "the most alike is not the gone one";
}

TEST(JoinPolicy, NamesEveryRule) {
  EXPECT_STREQ(JoinRuleName(JoinRule::kHereAndAlike), "here_and_alike");
  EXPECT_STREQ(JoinRuleName(JoinRule::kGone), "gone");
  EXPECT_STREQ(JoinRuleName(JoinRule::kGoneAhead), "gone_ahead");
  EXPECT_STREQ(JoinRuleName(JoinRule::kNew), "new");
  EXPECT_STREQ(JoinRuleName(JoinRule::kNone), "");
}

}  // namespace
}  // namespace semap
