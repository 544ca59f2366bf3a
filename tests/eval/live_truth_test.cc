// Scoring the live service against the simulator's truth: each part of the object rule
// judged by what the server had said before each decision.

#include "eval/live_truth.h"

#include <gtest/gtest.h>

namespace semap::eval {
namespace {

LearnedObservation Seen(int32_t truth, uint64_t object, const std::string& rule) {
  LearnedObservation o;
  o.truth = truth;
  o.object = object;
  o.rule = rule;
  return o;
}

TEST(LiveTruth, EachRuleIsRightWhenItsObjectHeldTheSameThingBefore) {
  const std::vector<LearnedObservation> observations = {
      Seen(7, 1, "new"),    // right: 7 not learned before
      Seen(7, 1, "near"),   // right: object 1 held 7
      Seen(8, 1, "near"),   // wrong: object 1 held 7
      Seen(8, 2, "new"),    // wrong: 8 was learned before (into 1)
      Seen(-1, 2, "alike"), // unknown: no truth
      Seen(9, 3, "alike"),  // unknown: object 3 held nothing known
      Seen(8, 1, "gone"),   // wrong: object 1 held 7 twice, 8 once
      Seen(9, 3, ""),       // no decision
  };
  const std::map<std::string, RuleCounts> counts = CountRules(observations);
  ASSERT_EQ(counts.size(), 4u);
  const RuleCounts& fresh = counts.at("new");
  EXPECT_EQ(fresh.decisions, 2);
  EXPECT_EQ(fresh.right, 1);
  EXPECT_EQ(fresh.wrong, 1);
  const RuleCounts& near = counts.at("near");
  EXPECT_EQ(near.right, 1);
  EXPECT_EQ(near.wrong, 1);
  const RuleCounts& alike = counts.at("alike");
  EXPECT_EQ(alike.decisions, 2);
  EXPECT_EQ(alike.unknown, 2);
  EXPECT_EQ(counts.at("gone").wrong, 1);
}

// The walker's re-observations join its first object easily once its tracks are told
// apart: the things' own join rate is counted without them, and so are the objects.
TEST(LiveTruth, ThingsAreCountedApartFromTheWalker) {
  auto seen = [](int32_t truth, uint64_t object, bool is_new) {
    LearnedObservation o = Seen(truth, object, is_new ? "new" : "near");
    o.live_object = object;
    o.is_new = is_new;
    o.views = 10;
    return o;
  };
  constexpr int32_t kWalker = 1000;
  const std::vector<LearnedObservation> observations = {
      seen(kWalker, 1, true), seen(kWalker, 1, false), seen(kWalker, 1, false),
      seen(7, 2, true),       seen(7, 3, true),        seen(7, 2, false),
  };
  const LiveCounts counts = CountLive(observations, 3, 5, kWalker);
  EXPECT_EQ(counts.reobservations, 4);
  EXPECT_EQ(counts.joined, 3);
  EXPECT_EQ(counts.reobservations_of_things, 2);
  EXPECT_EQ(counts.joined_of_things, 1);
  EXPECT_EQ(ObjectsMostlyOfThingsBut(observations, kWalker), (std::set<uint64_t>{2, 3}));
  EXPECT_EQ(ObjectsMostlyOf(observations, kWalker), (std::set<uint64_t>{1}));
}

}  // namespace
}  // namespace semap::eval
