// Refining with hindsight (core/memory/refinement.h): what the on-line step could not
// know when it decided. A thing is in one place at a time, so an object seen in two
// places in one session holds two things and is split; a thing that left its place
// before another appeared, alike both ways and ahead of every other choice, is that thing
// moved, and the two objects are joined. Each on worlds of words whose truth is known.

#include "core/memory/refinement.h"

#include <gtest/gtest.h>

#include "core/memory/object_learning.h"
#include "tests/support/learning_days.h"

namespace semap {
namespace {

using ::semap::testing::LearningDays;
using ::semap::testing::Words;
using Days = LearningDays;

bool HasEvent(const RefineResult& r, ObjectEvent::Kind kind) {
  for (const ObjectEvent& e : r.events) {
    if (e.kind == kind) return true;
  }
  return false;
}

// Every part of every model of the object lies within `radius` of `where`.
bool AllSeenNear(const ObjectLearning& learning, ObjectId id, Eigen::Vector2d where, double radius) {
  for (ModelId m : learning.objects().Find(id)->models) {
    for (const Observation& part : PartsOf(learning.learner_memory().model(m))) {
      if (!part.placed || (part.position - where).norm() > radius) return false;
    }
  }
  return true;
}

const Eigen::Vector2d kA{0, 0}, kB{5, 0}, kC{0, 6};

// Two things alike enough that the on-line step took the second, seen 5 m away in the
// same tour, for the first: refinement splits them by where they were at once.
TEST(Refinement, AnObjectSeenInTwoPlacesInOneTourIsSplitAndTheTwoAreHeldApart) {
  Days run;
  const ObjectId chair = run.See("day1", Words(0, 20), kA);
  ASSERT_EQ(run.See("day1", Union(Words(0, 18), Words(200, 204)), kB), chair) << "the on-line step joined them";
  run.See("day2", Union(Words(0, 19), Words(300, 301)), kA);
  run.See("day2", Union(Words(0, 17), Words(210, 214)), kB);
  ASSERT_EQ(run.LiveObjects(), 1u);
  const RefineResult refined = run.Refine();
  EXPECT_EQ(refined.objects_split, 1u);
  EXPECT_EQ(refined.parts_split_off, 1u);
  ASSERT_EQ(run.LiveObjects(), 2u);
  ASSERT_TRUE(HasEvent(refined, ObjectEvent::Kind::kSplit));
  const ObjectId part = refined.events.front().object;
  EXPECT_EQ(run.Object(part).split_from, chair);
  EXPECT_TRUE(run.learning.objects().HeldApart(chair, part));
  EXPECT_TRUE(AllSeenNear(run.learning, chair, kA, 0.5)) << "the id stays where it was first seen as often";
  EXPECT_TRUE(AllSeenNear(run.learning, part, kB, 0.5));
  EXPECT_NEAR((run.Object(part).last->position - kB).norm(), 0.0, 1e-9) << "where-is answers the part's own place";
  EXPECT_NEAR((run.Object(chair).last->position - kA).norm(), 0.0, 1e-9);
  EXPECT_EQ(refined.moved.size(), 2u) << "the two observations at B moved, and are reported";
  EXPECT_TRUE(run.learning.CheckInvariants().ok()) << run.learning.CheckInvariants();
  // Held apart: the same two are never merged again, by learning or by a refinement.
  run.See("day3", Union(Words(0, 18), Words(200, 204)), kB);
  EXPECT_EQ(run.LiveObjects(), 2u);
  const RefineResult again = run.Refine();
  EXPECT_EQ(again.objects_split, 0u);
  EXPECT_EQ(again.merges, 0u);
  EXPECT_TRUE(run.learning.CheckInvariants().ok());
}

// Three things taken for one, seen at three places in one tour: every two are held apart,
// not only each with the one that kept the id, and no later learning links any two.
TEST(Refinement, ThreeThingsSeenAtOnceAreEachHeldApartFromEachOtherAndNeverLinkedAgain) {
  Days run;
  const ObjectId chair = run.See("day1", Words(0, 20), kA);
  ASSERT_EQ(run.See("day1", Union(Words(0, 18), Words(200, 204)), kB), chair);
  ASSERT_EQ(run.See("day1", Union(Words(0, 18), Words(300, 304)), kC), chair);
  run.See("day2", Union(Words(0, 19), Words(400, 401)), kA);
  const RefineResult refined = run.Refine();
  ASSERT_EQ(refined.parts_split_off, 2u);
  std::vector<ObjectId> things{chair};
  for (const ObjectEvent& e : refined.events) {
    if (e.kind == ObjectEvent::Kind::kSplit) things.push_back(e.object);
  }
  ASSERT_EQ(things.size(), 3u);
  for (std::size_t a = 0; a < things.size(); ++a) {
    for (std::size_t b = a + 1; b < things.size(); ++b) {
      EXPECT_TRUE(run.learning.objects().HeldApart(things[a], things[b])) << things[a] << " and " << things[b];
    }
  }
  // A view like all three, seen between them, links none of them to another.
  run.See("day3", Union(Words(0, 19), Words(200, 202)), {2.5, 2.0});
  const ClusterMemory& memory = run.learning.learner_memory();
  for (const auto& [m, model] : memory.models()) {
    for (const auto& [n, weight] : memory.Edges(m)) {
      EXPECT_FALSE(run.learning.objects().HeldApart(run.learning.objects().OwnerOf(m), run.learning.objects().OwnerOf(n)))
          << "models " << m << " and " << n << " of objects held apart are linked";
    }
  }
  EXPECT_TRUE(run.learning.CheckInvariants().ok()) << run.learning.CheckInvariants();
}

// A union model the learner made of views of the two things is taken apart again into
// the observations it was made of: unions keep their parts.
TEST(Refinement, AUnionOfTwoThingsIsTakenApartIntoItsParts) {
  ObjectLearning::Options options;
  options.learner = GraphClusterer::Options::Consolidating();
  options.learner.max_models_per_cluster = 2;
  Days run(options);
  run.See("day1", Words(0, 20), kA);
  run.See("day1", Union(Words(0, 19), Words(300, 302)), kB);  // most like the first: they unite
  run.See("day1", Union(Words(0, 16), Words(400, 404)), kA);
  bool spans = false;
  for (const auto& [id, model] : run.learning.learner_memory().models()) {
    for (const Observation& a : model.parts) {
      for (const Observation& b : model.parts) spans = spans || (a.position - b.position).norm() > 1.0;
    }
  }
  ASSERT_TRUE(spans) << "the learner united views seen 5 m apart";
  const RefineResult refined = run.Refine();
  EXPECT_GE(refined.models_taken_apart, 1u);
  ASSERT_EQ(run.LiveObjects(), 2u);
  for (const auto& [id, object] : run.learning.objects().objects()) {
    if (!object.alive()) continue;
    const Eigen::Vector2d where = object.last->position;
    EXPECT_TRUE(AllSeenNear(run.learning, id, where, 0.5)) << "object " << id << " holds views of both places";
  }
  EXPECT_EQ(refined.observations, 3u);
  EXPECT_TRUE(run.learning.CheckInvariants().ok()) << run.learning.CheckInvariants();
}

// The box carried from A to B and turned: its first views at B are too little alike for
// the on-line step (0.25, under every bar), so they made a new object. Seen more at B,
// and nothing else having left its place, hindsight joins them.
TEST(Refinement, AThingThatLeftItsPlaceIsJoinedToTheOneThatAppearedLikeIt) {
  Days run;
  const ObjectId box = run.See("day1", Words(0, 20), kA);
  run.See("day1", Words(100, 120), kC);  // a bin, there all along
  run.See("day2", Words(0, 20), kA);
  run.See("day2", Words(100, 120), kC);
  run.SeeGone(box);
  const ObjectId appeared = run.See("day3", Union(Words(15, 20), Words(500, 515)), kB);
  ASSERT_NE(appeared, box) << "too little alike on-line";
  run.See("day3", Words(100, 120), kC);
  run.See("day4", Union(Words(12, 20), Words(500, 515)), kB);
  run.See("day4", Words(100, 120), kC);
  const RefineResult refined = run.Refine();
  EXPECT_EQ(refined.merges, 1u);
  EXPECT_TRUE(HasEvent(refined, ObjectEvent::Kind::kMerged));
  ASSERT_EQ(run.learning.objects().Find(appeared)->id, box) << "the older id is kept";
  EXPECT_NEAR((run.Object(box).last->position - kB).norm(), 0.0, 1e-9) << "where-is gives the new place";
  EXPECT_EQ(run.LiveObjects(), 2u);
  EXPECT_TRUE(run.learning.CheckInvariants().ok());
}

// The same, but the box was still seen at A in the tour that saw the new thing at B:
// two things, whatever their likeness.
TEST(Refinement, ThingsSeenInOneTourAtTwoPlacesAreNeverJoined) {
  Days run;
  const ObjectId box = run.See("day1", Words(0, 20), kA);
  run.See("day2", Union(Words(15, 20), Words(500, 515)), kB);
  run.See("day2", Words(0, 20), kA);
  run.SeeGone(box);
  run.See("day3", Union(Words(12, 20), Words(500, 515)), kB);
  const RefineResult refined = run.Refine();
  EXPECT_EQ(refined.merges, 0u);
  EXPECT_EQ(run.LiveObjects(), 2u);
}

// Where two things left their places and one alike both appeared, the choice is not
// obvious: nothing is joined.
TEST(Refinement, NoJoinWhenTwoGoneThingsAreAboutAsLikeTheOneThatAppeared) {
  Days run;
  const ObjectId box = run.See("day1", Words(0, 20), kA);
  const ObjectId crate = run.See("day1", Union(Words(10, 20), Words(600, 615)), kC);
  ASSERT_NE(crate, box);
  run.See("day1", Words(0, 20), kA);  // the box seen again after the crate: neither appeared after the other left
  run.SeeGone(box);
  run.SeeGone(crate);
  run.See("day2", Union(Words(12, 20), Words(500, 515)), kB);
  run.See("day3", Union(Words(12, 20), Words(500, 515)), kB);
  ASSERT_EQ(run.LiveObjects(), 3u);
  const RefineResult refined = run.Refine();
  EXPECT_EQ(refined.merges, 0u);
  EXPECT_EQ(run.LiveObjects(), 3u);
}

// A named object split keeps its name where its id stays; a name and a different name
// are never joined.
TEST(Refinement, NamesStayWithTheIdAndTwoNamesAreNeverJoined) {
  Days run;
  const ObjectId chair = run.See("day1", Words(0, 20), kA);
  run.See("day1", Union(Words(0, 18), Words(200, 204)), kB);
  run.See("day2", Union(Words(0, 19), Words(300, 301)), kA);
  ASSERT_TRUE(run.learning.Label(chair, "armchair", run.now).ok());
  const RefineResult refined = run.Refine();
  ASSERT_EQ(refined.parts_split_off, 1u);
  EXPECT_EQ(run.Object(chair).label, "armchair");
  EXPECT_TRUE(run.Object(refined.events.front().object).label.empty());

  Days named;
  const ObjectId box = named.See("day1", Words(0, 20), kA);
  named.SeeGone(box);
  const ObjectId other = named.See("day2", Union(Words(15, 20), Words(500, 515)), kB);
  ASSERT_NE(other, box);
  ASSERT_TRUE(named.learning.Label(box, "box", named.now).ok());
  ASSERT_TRUE(named.learning.Label(other, "bin", named.now).ok());
  EXPECT_EQ(named.Refine().merges, 0u);
}

}  // namespace
}  // namespace semap
