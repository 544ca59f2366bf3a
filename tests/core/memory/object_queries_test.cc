// ListObjects, ObjectsNear and WhereIs's ranking, on a memory restored with known objects.

#include "core/memory/object_queries.h"

#include <gtest/gtest.h>

namespace semap {
namespace {

LearnedObject Seen(ObjectId id, Eigen::Vector2d at, double when, std::string label = "") {
  LearnedObject o;
  o.id = id;
  o.label = std::move(label);
  ObjectSighting s;
  s.object = id;
  s.position = at;
  s.seen_at = when;
  o.last = s;
  o.recent.push_back(s);
  o.places.push_back({at, 1, when});
  o.sighting_count = 1;
  return o;
}

ObjectMemory Sample() {
  ObjectMemory memory({});
  EXPECT_TRUE(memory.Restore(Seen(1, {0, 0}, 100, "sofa")).ok());
  EXPECT_TRUE(memory.Restore(Seen(2, {5, 5}, 200)).ok());
  EXPECT_TRUE(memory.Restore(Seen(3, {1, 0}, 300, "bin")).ok());
  LearnedObject merged = Seen(4, {9, 9}, 50);
  merged.merged_into = 1;
  EXPECT_TRUE(memory.Restore(merged).ok());
  return memory;
}

TEST(ObjectQueries, ListsLiveObjectsByFilterInPages) {
  const ObjectMemory memory = Sample();
  ObjectFilter all;
  ObjectPage first = ListObjects(memory, all, 0, 2);
  ASSERT_EQ(first.objects.size(), 2u);
  EXPECT_EQ(first.next_after, 2u);
  ObjectPage second = ListObjects(memory, all, first.next_after, 2);
  ASSERT_EQ(second.objects.size(), 1u);
  EXPECT_EQ(second.objects[0]->id, 3u);
  EXPECT_EQ(second.next_after, 0u) << "the merged object 4 is not listed";

  ObjectFilter labelled;
  labelled.labels = ObjectFilter::Labels::kLabelled;
  EXPECT_EQ(ListObjects(memory, labelled, 0, 10).objects.size(), 2u);
  ObjectFilter recent;
  recent.seen_since = 150;
  EXPECT_EQ(ListObjects(memory, recent, 0, 10).objects.size(), 2u);
  ObjectFilter region;
  region.region = {{-1, -1}, {2, 2}};
  EXPECT_EQ(ListObjects(memory, region, 0, 10).objects.size(), 2u);
}

// Thesis 3.5.2's walker is a fifth of a house's observations: things that move on their
// own are not objects to find, and are listed only when asked for.
TEST(ObjectQueries, ThingsThatMoveOnTheirOwnAreLeftOutUnlessAskedFor) {
  ObjectMemory memory({});
  ASSERT_TRUE(memory.Restore(Seen(1, {0, 0}, 100, "sofa")).ok());
  LearnedObject walker = Seen(2, {0.5, 0}, 200);
  walker.moves_on_its_own = true;
  ASSERT_TRUE(memory.Restore(walker).ok());
  ObjectFilter by_default;
  ObjectPage listed = ListObjects(memory, by_default, 0, 10);
  ASSERT_EQ(listed.objects.size(), 1u);
  EXPECT_EQ(listed.objects[0]->id, 1u);
  ObjectFilter with_moving;
  with_moving.include_moving = true;
  EXPECT_EQ(ListObjects(memory, with_moving, 0, 10).objects.size(), 2u);
  ASSERT_EQ(ObjectsNear(memory, {0, 0}, 1, 10).size(), 1u);
  EXPECT_EQ(ObjectsNear(memory, {0, 0}, 1, 10).front()->id, 1u);
  EXPECT_EQ(ObjectsNear(memory, {0, 0}, 1, 10, true).size(), 2u);
}

TEST(ObjectQueries, ObjectsNearComeNearestFirst) {
  const ObjectMemory memory = Sample();
  const std::vector<const LearnedObject*> near = ObjectsNear(memory, {0.9, 0}, 1.5, 10);
  ASSERT_EQ(near.size(), 2u);
  EXPECT_EQ(near[0]->id, 3u);
  EXPECT_EQ(near[1]->id, 1u);
  EXPECT_TRUE(ObjectsNear(memory, {50, 50}, 1, 10).empty());
}

TEST(ObjectQueries, WhereIsGivesTheLastPlaceThenTheUsualOnesByConfidence) {
  LearnedObject o = Seen(1, {3, 3}, 1000);
  o.places = {{{0, 0}, 5, 900}, {{3, 3}, 1, 1000}, {{8, 0}, 2, 990}};
  const PlaceOptions options;
  const std::vector<RankedPlace> ranked = RankPlaces(o, 1000, 5, options);
  ASSERT_EQ(ranked.size(), 3u);
  EXPECT_TRUE(ranked[0].last_place);
  EXPECT_EQ(ranked[0].position, Eigen::Vector2d(3, 3));
  EXPECT_DOUBLE_EQ(ranked[0].confidence, 1.0);
  EXPECT_EQ(ranked[1].position, Eigen::Vector2d(0, 0)) << "seen five times of eight";
  EXPECT_GT(ranked[1].confidence, ranked[2].confidence);
  // A day later every place is believed half as much.
  const std::vector<RankedPlace> later = RankPlaces(o, 1000 + options.half_life_s, 5, options);
  EXPECT_NEAR(later[0].confidence, 0.5, 1e-9);
  EXPECT_EQ(RankPlaces(o, 1000, 1, options).size(), 1u);
}

TEST(ObjectQueries, AnObjectSeenGoneIsNotBelievedAtItsLastPlace) {
  LearnedObject o = Seen(1, {3, 3}, 1000);
  o.places = {{{0, 0}, 5, 900}, {{3, 3}, 1, 1000}};
  const std::vector<RankedPlace> ranked = RankPlaces(o, 1000, 5, PlaceOptions{}, /*seen_gone=*/true);
  ASSERT_EQ(ranked.size(), 2u);
  EXPECT_TRUE(ranked[0].last_place) << "still the last place known";
  EXPECT_TRUE(ranked[0].seen_gone);
  EXPECT_DOUBLE_EQ(ranked[0].confidence, 0.0);
  EXPECT_FALSE(ranked[1].seen_gone);
  EXPECT_GT(ranked[1].confidence, 0.0) << "it may be back where it usually is";
}

}  // namespace
}  // namespace semap
