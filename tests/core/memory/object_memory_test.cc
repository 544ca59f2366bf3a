// The object memory's rule (core/memory/object_memory.h, objects.proto): ids that stay
// through the learner's cuts, merges that keep the labelled (else older) id, splits that
// give the part a new id, names as constraints, sightings and forgetting.

#include "core/memory/object_memory.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/learning/graph_clusterer.h"

namespace semap {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

GraphOfViews Words(int from, int to, DescriptorType type = DescriptorType::kTld) {
  GraphOfViews g;
  for (int i = from; i < to; ++i) g.AddNode({type, i});
  return g;
}

GraphOfViews Join(const GraphOfViews& a, const GraphOfViews& b) { return Union(a, b); }

std::vector<ObjectEvent::Kind> Kinds(const std::vector<ObjectEvent>& events) {
  std::vector<ObjectEvent::Kind> kinds;
  for (const ObjectEvent& e : events) kinds.push_back(e.kind);
  return kinds;
}

// A learner and its object memory, stepped as the pipeline steps them.
class Memory {
 public:
  explicit Memory(GraphClusterer::Options learner = {}, ObjectMemory::Options objects = {})
      : learner_(learner), objects_(objects) {
    learner_.SetModelClasses([this](ModelId m) { return objects_.ClassOf(m); });
  }

  ObjectMemory::StepResult Learn(const GraphOfViews& graph, Eigen::Vector2d at = {0, 0}, double now = 0,
                                 bool moving = false, ViewSectors seen_from = 0) {
    Observation o;
    o.graph = graph;
    o.length = static_cast<double>(graph.size());
    const std::vector<ObjectMemory::Match> before = objects_.Recognise(graph);
    last_ = learner_.Learn(o);
    ObjectMemory::Where where;
    where.known = true;
    where.position = at;
    where.now = now;
    where.moving = moving;
    where.seen_from = seen_from;
    where.session_id = "s";
    ObjectMemory::StepResult result = objects_.Apply(last_, before, learner_.memory(), where);
    ExpectInvariants();
    return result;
  }

  // After every step, and at the end of every test (when the fixture goes).
  void ExpectInvariants() const {
    const absl::Status invariants = objects_.CheckInvariants(learner_.memory());
    EXPECT_TRUE(invariants.ok()) << invariants;
  }
  ~Memory() { ExpectInvariants(); }

  std::size_t LiveObjects() const {
    return std::count_if(objects_.objects().begin(), objects_.objects().end(),
                         [](const auto& o) { return o.second.alive(); });
  }

  GraphClusterer learner_;
  ObjectMemory objects_;
  LearnResult last_;
};

TEST(ObjectMemory, AFirstObservationIsANewObjectSeenWhereItsTrackEnded) {
  Memory m;
  const ObjectMemory::StepResult step = m.Learn(Words(0, 20), {2.0, 3.0}, 100.0);
  ASSERT_NE(step.object, 0u);
  EXPECT_THAT(Kinds(step.events), ElementsAre(ObjectEvent::Kind::kNew));
  ASSERT_TRUE(step.sighting.has_value());
  EXPECT_EQ(step.sighting->position, Eigen::Vector2d(2.0, 3.0));
  EXPECT_DOUBLE_EQ(step.sighting->seen_at, 100.0);
  const LearnedObject* o = m.objects_.Find(step.object);
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->sighting_count, 1u);
  EXPECT_EQ(o->models.size(), 1u);
}

TEST(ObjectMemory, AnObjectSeenOftenKeepsOneIdThoughTheLearnerCutsItIntoSeveralClusters) {
  GraphClusterer::Options learner;
  learner.max_models_per_cluster = 2;
  learner.max_edges_per_model = 1;
  Memory m(learner);
  const ObjectId first = m.Learn(Words(0, 30)).object;
  // Partial views of one object, each mostly shared with what is known of it.
  for (int k = 1; k <= 12; ++k) {
    const ObjectMemory::StepResult step = m.Learn(Words(k * 2, 30 + k * 2));
    EXPECT_EQ(step.object, first) << "observation " << k;
  }
  EXPECT_EQ(m.LiveObjects(), 1u);
  EXPECT_GT(m.learner_.memory().clusters().size(), 1u) << "the test needs the learner to cut for size";
  EXPECT_EQ(m.objects_.Find(first)->sighting_count, 13u);
}

TEST(ObjectMemory, TwoObjectsTheLearnerLinksStronglyMergeIntoTheOlderId) {
  Memory m;
  const ObjectId a = m.Learn(Words(0, 20)).object;
  const ObjectId b = m.Learn(Words(100, 120)).object;
  ASSERT_NE(a, b);
  // An observation of both halves: it is most of each, so the learner links all three.
  const ObjectMemory::StepResult bridge = m.Learn(Join(Words(0, 20), Words(100, 120)));
  EXPECT_EQ(bridge.object, a);
  EXPECT_EQ(m.LiveObjects(), 1u);
  ASSERT_THAT(Kinds(bridge.events), testing::Contains(ObjectEvent::Kind::kMerged));
  EXPECT_EQ(m.objects_.Find(b), m.objects_.Find(a)) << "the merged id answers with the object it joined";
  EXPECT_EQ(m.objects_.objects().at(b).merged_into, a);
}

TEST(ObjectMemory, AMergeKeepsTheLabelledIdEvenWhenItIsTheYounger) {
  Memory m;
  const ObjectId a = m.Learn(Words(0, 20)).object;
  const ObjectId b = m.Learn(Words(100, 120)).object;
  ASSERT_TRUE(m.objects_.Label(b, "armchair", 1.0).ok());
  m.Learn(Join(Words(0, 20), Words(100, 120)));
  ASSERT_EQ(m.LiveObjects(), 1u);
  EXPECT_EQ(m.objects_.Find(a)->id, b);
  EXPECT_EQ(m.objects_.Find(a)->label, "armchair");
}

TEST(ObjectMemory, ObjectsWithDifferentNamesAreNeverPutInOneCluster) {
  Memory m;
  const ObjectId a = m.Learn(Words(0, 20)).object;
  const ObjectId b = m.Learn(Words(100, 120)).object;
  ASSERT_TRUE(m.objects_.Label(a, "chair", 1.0).ok());
  ASSERT_TRUE(m.objects_.Label(b, "table", 1.0).ok());
  for (int k = 0; k < 5; ++k) m.Learn(Join(Words(0, 20), Words(100, 120)));
  EXPECT_NE(m.objects_.Find(a), m.objects_.Find(b));
  EXPECT_EQ(m.objects_.Find(a)->label, "chair");
  EXPECT_EQ(m.objects_.Find(b)->label, "table");
  for (const auto& [id, cluster] : m.learner_.memory().clusters()) {
    std::set<std::string> names;
    for (ModelId model : cluster.members) {
      if (!m.objects_.ClassOf(model).empty()) names.insert(m.objects_.ClassOf(model));
    }
    EXPECT_LE(names.size(), 1u) << "cluster " << id;
  }
}

// How many names the learner's most named cluster holds.
std::size_t MostNamesInACluster(const Memory& m) {
  std::size_t most = 0;
  for (const auto& [id, cluster] : m.learner_.memory().clusters()) {
    std::set<std::string> names;
    for (ModelId model : cluster.members) {
      if (!m.objects_.ClassOf(model).empty()) names.insert(m.objects_.ClassOf(model));
    }
    most = std::max(most, names.size());
  }
  return most;
}

TEST(ObjectMemory, NamingTwoObjectsThatShareAClusterCutsTheClusterBetweenThem) {
  Memory m;
  const ObjectId a = m.Learn(Words(0, 20)).object;
  const ObjectId b = m.Learn(Words(100, 120)).object;
  // A little of each: the learner links it weakly to both, and one cluster holds both
  // objects without merging them.
  m.Learn(Join(Words(0, 6), Words(100, 106)));
  ASSERT_EQ(m.learner_.memory().clusters().size(), 1u);
  ASSERT_NE(m.objects_.Find(a), m.objects_.Find(b));
  ASSERT_TRUE(m.objects_.Label(a, "chair", 1.0).ok());
  ASSERT_TRUE(m.objects_.Label(b, "table", 1.0).ok());
  ASSERT_EQ(MostNamesInACluster(m), 2u) << "naming alone leaves them together";
  const LearnResult separated = m.learner_.SeparateClasses();
  m.objects_.Apply(separated, {}, m.learner_.memory(), {});
  EXPECT_EQ(MostNamesInACluster(m), 1u);
  EXPECT_EQ(m.objects_.Find(a)->label, "chair");
  EXPECT_EQ(m.objects_.Find(b)->label, "table");
  EXPECT_EQ(m.objects_.Find(b)->models.size(), 1u) << "the table keeps its observation";
  EXPECT_EQ(m.LiveObjects(), 2u);
}

TEST(ObjectMemory, GivingTwoObjectsOneNameMergesThem) {
  Memory m;
  const ObjectId a = m.Learn(Words(0, 20), {0, 0}, 10).object;
  const ObjectId b = m.Learn(Words(100, 120), {5, 0}, 20).object;
  ASSERT_TRUE(m.objects_.Label(a, "bin", 30).ok());
  absl::StatusOr<std::vector<ObjectEvent>> events = m.objects_.Label(b, "bin", 40);
  ASSERT_TRUE(events.ok());
  // The bin was last seen at the second's place, 5 m away: for a watcher it moved there.
  EXPECT_THAT(Kinds(*events),
              ElementsAre(ObjectEvent::Kind::kLabelled, ObjectEvent::Kind::kMerged, ObjectEvent::Kind::kMoved));
  EXPECT_EQ(m.LiveObjects(), 1u);
  EXPECT_EQ(m.objects_.FindByLabel("bin")->id, a) << "both named: the older id stays";
  EXPECT_EQ(m.objects_.Find(a)->last->position, Eigen::Vector2d(5, 0));
  EXPECT_EQ(m.objects_.Find(b)->id, a);
  EXPECT_EQ(m.objects_.Find(a)->models.size(), 2u);
}

TEST(ObjectMemory, APartTheLearnerSeparatesGetsANewIdUnlessItStillLooksLikeItsObject) {
  for (const bool still_alike : {false, true}) {
    Memory m;
    const ObjectId o = m.Learn(Words(0, 10)).object;
    ASSERT_EQ(m.Learn(still_alike ? Words(3, 12) : Words(8, 40)).object, o);
    ClusterMemory& memory = m.learner_.mutable_memory();
    ASSERT_EQ(memory.clusters().size(), 1u);
    const std::set<ModelId> members = memory.clusters().begin()->second.members;
    ASSERT_EQ(members.size(), 2u);
    // The learner drops the link (as FILTER_EDGES does), and the cluster falls apart.
    LearnResult step;
    memory.BeginStep();
    memory.RemoveEdge(*members.begin(), *members.rbegin());
    memory.Recluster(members);
    step.kept = false;
    step.changes = memory.TakeChanges();
    ObjectMemory::Where nowhere;
    const ObjectMemory::StepResult applied = m.objects_.Apply(step, {}, memory, nowhere);
    if (still_alike) {
      EXPECT_TRUE(applied.events.empty());
      EXPECT_EQ(m.LiveObjects(), 1u);
    } else {
      ASSERT_THAT(Kinds(applied.events), ElementsAre(ObjectEvent::Kind::kSplit));
      EXPECT_THAT(applied.events[0].related, ElementsAre(o));
      EXPECT_EQ(m.LiveObjects(), 2u);
      EXPECT_EQ(m.objects_.Find(o)->models.size(), 1u) << "the larger part keeps the id";
      EXPECT_EQ(m.objects_.Find(applied.events[0].object)->split_from, o);
    }
  }
}

TEST(ObjectMemory, ASightingFarFromTheLastOneIsAMove) {
  ObjectMemory::Options options;
  Memory m({}, options);
  const ObjectId o = m.Learn(Words(0, 20), {1, 1}, 10).object;
  const ObjectMemory::StepResult near = m.Learn(Words(0, 20), {1.2, 1.1}, 20);
  EXPECT_EQ(near.object, o);
  EXPECT_FALSE(near.sighting->moved);
  const ObjectMemory::StepResult far = m.Learn(Words(0, 20), {4, 1}, 30);
  EXPECT_EQ(far.object, o);
  EXPECT_TRUE(far.sighting->moved);
  EXPECT_THAT(Kinds(far.events), ElementsAre(ObjectEvent::Kind::kMoved));
  EXPECT_EQ(m.objects_.Find(o)->last->position, Eigen::Vector2d(4, 1));
  EXPECT_EQ(m.objects_.Find(o)->recent.front().seen_at, 30.0) << "newest first";
}

// Two views far apart that share 3 of their 20 words: a likeness of 0.15, below what an
// object seen elsewhere needs (0.5), above what a gone object needs where the site's views
// tell things apart well enough to lower it to 0.1.
const GraphOfViews kSeenFirst = Words(0, 20);
const GraphOfViews kSomewhatAlike = Words(17, 37);
const Eigen::Vector2d kFirstPlace(1, 1), kElsewhere(6, 4);

ObjectMemory::Options GoneObjectsJoinAt(double likeness) {
  ObjectMemory::Options options;
  options.join.join_likeness_missing = likeness;
  return options;
}

void SeeThrough(Memory& m, ObjectId o, double now) {
  for (int i = 0; i < ObjectMemory::Options{}.absence.scans_to_miss; ++i) {
    m.objects_.LookedAtPlace(o, PlaceLook::kSeenThrough, now);
  }
}

TEST(ObjectMemory, TheSidesAThingWasSeenFromAddUpWhereItStandsAndStartAgainWhenItMoves) {
  Memory m;
  const ObjectId o = m.Learn(Words(0, 20), {1, 1}, 10, false, 0b11).object;
  EXPECT_EQ(m.objects_.Find(o)->seen_from, 0b11u);
  ASSERT_EQ(m.Learn(Words(0, 20), {1.1, 1}, 20, false, 0b1100).object, o);
  EXPECT_EQ(m.objects_.Find(o)->seen_from, 0b1111u) << "seen in the same place from two more sides";
  const ObjectMemory::StepResult moved = m.Learn(Words(0, 20), {4, 1}, 30, false, 0b10000);
  ASSERT_EQ(moved.object, o);
  ASSERT_TRUE(moved.sighting->moved);
  EXPECT_EQ(m.objects_.Find(o)->seen_from, 0b10000u) << "moved, and perhaps turned: what was seen before says nothing";
}

TEST(ObjectMemory, TwoObjectsOfOnePlaceMergedKeepTheSidesEitherWasSeenFrom) {
  Memory m;
  const ObjectId a = m.Learn(Words(0, 20), {1, 1}, 10, false, 0b001).object;
  const ObjectId b = m.Learn(Words(100, 120), {1.2, 1}, 20, false, 0b010).object;
  ASSERT_NE(a, b);
  ASSERT_EQ(m.Learn(Words(0, 20), {1, 1}, 30, false, 0b100).object, a);
  ASSERT_TRUE(m.objects_.Label(a, "box", 40).ok());
  ASSERT_TRUE(m.objects_.Label(b, "box", 41).ok()) << "one name: the user says they are one";
  ASSERT_EQ(m.objects_.Find(b)->id, a);
  EXPECT_EQ(m.objects_.Find(a)->seen_from, 0b111u) << "the keeper's place stands, and b was seen there too";
}

TEST(ObjectMemory, AThingThatAppearsElsewhereIsTakenForOneSeenGoneIfSomewhatAlike) {
  Memory control;
  const ObjectId there = control.Learn(kSeenFirst, kFirstPlace, 10).object;
  EXPECT_NE(control.Learn(kSomewhatAlike, kElsewhere, 30).object, there) << "as alike, but not known to be gone";

  Memory m({}, GoneObjectsJoinAt(0.1));
  const ObjectId o = m.Learn(kSeenFirst, kFirstPlace, 10).object;
  const int enough = ObjectMemory::Options{}.absence.scans_to_miss;
  for (int i = 1; i < enough; ++i) m.objects_.LookedAtPlace(o, PlaceLook::kSeenThrough, 20);
  m.objects_.LookedAtPlace(o, PlaceLook::kSomethingThere, 20);
  m.objects_.LookedAtPlace(o, PlaceLook::kSeenThrough, 20);
  EXPECT_FALSE(m.objects_.Missing(o)) << "a return from the place starts the count again";
  for (int i = 0; i < enough; ++i) m.objects_.LookedAtPlace(o, PlaceLook::kNotSeen, 20);
  EXPECT_FALSE(m.objects_.Missing(o)) << "scans that did not see the place say nothing";
  SeeThrough(m, o, 20);
  EXPECT_TRUE(m.objects_.Missing(o));
  const ObjectMemory::StepResult moved = m.Learn(kSomewhatAlike, kElsewhere, 30);
  EXPECT_EQ(moved.object, o);
  EXPECT_THAT(Kinds(moved.events), ElementsAre(ObjectEvent::Kind::kMoved));
  EXPECT_FALSE(m.objects_.Missing(o)) << "found again";
  EXPECT_EQ(m.LiveObjects(), 1u);

  Memory by_default;  // where laser views alone tell little (docs/results.md)
  const ObjectId chair = by_default.Learn(kSeenFirst, kFirstPlace, 10).object;
  SeeThrough(by_default, chair, 20);
  EXPECT_NE(by_default.Learn(kSomewhatAlike, kElsewhere, 30).object, chair);
  EXPECT_EQ(by_default.Learn(kSeenFirst, kElsewhere, 40).object, chair) << "seen just as it was";
}

TEST(ObjectMemory, ANewThingUnlikeEveryObjectGoneIsNewStill) {
  Memory m({}, GoneObjectsJoinAt(0.1));
  const ObjectId o = m.Learn(kSeenFirst, kFirstPlace, 10).object;
  SeeThrough(m, o, 20);
  const ObjectMemory::StepResult other = m.Learn(Words(100, 120), kElsewhere, 30);
  EXPECT_NE(other.object, o);
  EXPECT_THAT(Kinds(other.events), ElementsAre(ObjectEvent::Kind::kNew));
  EXPECT_TRUE(m.objects_.Missing(o));
}

TEST(ObjectMemory, AnObjectFoundGoneAfterItWasSeenElsewhereIsReunitedWithWhatAppeared) {
  Memory m({}, GoneObjectsJoinAt(0.1));
  const ObjectId o = m.Learn(kSeenFirst, kFirstPlace, 10).object;
  const ObjectId appeared = m.Learn(kSomewhatAlike, kElsewhere, 30).object;
  ASSERT_NE(appeared, o);
  std::vector<ObjectEvent> events;
  for (int i = 0; i < ObjectMemory::Options{}.absence.scans_to_miss; ++i) {
    EXPECT_TRUE(events.empty()) << "found gone only at the last scan";
    events = m.objects_.LookedAtPlace(o, PlaceLook::kSeenThrough, 40);
  }
  ASSERT_THAT(Kinds(events), ElementsAre(ObjectEvent::Kind::kMerged, ObjectEvent::Kind::kMoved))
      << "reunited, and heard to have moved to where it appeared";
  EXPECT_EQ(events.front().object, o) << "the older id is kept";
  EXPECT_EQ(m.objects_.Find(appeared)->id, o);
  EXPECT_EQ(m.objects_.Find(o)->last->position, kElsewhere) << "it is where it was seen last";
  EXPECT_FALSE(m.objects_.Missing(o)) << "no scan has looked through its new place";
}

// The box of a room with a bin: carried and turned, it shows 9 of its 20 words (likeness
// 0.45, under the 0.5 a gone object needs) and 2 of the bin's (0.10). Among what it can be,
// the choice is obvious.
TEST(ObjectMemory, AThingFarMoreLikeAGoneObjectThanAnythingElseIsTakenForItBelowTheBar) {
  Memory m;
  const ObjectId box = m.Learn(Words(0, 20), kFirstPlace, 10).object;
  const ObjectId bin = m.Learn(Words(100, 120), {5, 5}, 11).object;
  SeeThrough(m, box, 20);
  const ObjectMemory::StepResult carried = m.Learn(Join(Words(11, 20), Join(Words(100, 102), Words(200, 209))), kElsewhere, 30);
  ASSERT_EQ(carried.candidates.size(), 2u);
  EXPECT_NEAR(carried.candidates[0].likeness, 0.45, 1e-9);
  EXPECT_EQ(carried.object, box);
  EXPECT_EQ(carried.rule, ObjectMemory::JoinRule::kGoneAhead);
  EXPECT_THAT(Kinds(carried.events), ElementsAre(ObjectEvent::Kind::kMoved));
  EXPECT_EQ(m.objects_.Find(box)->last->position, kElsewhere);
  EXPECT_NE(m.objects_.Find(bin), m.objects_.Find(box));
}

TEST(ObjectMemory, AGoneObjectOnlyALittleMoreAlikeThanAnotherIsNotChosenBelowTheBar) {
  Memory m;
  const ObjectId box = m.Learn(Words(0, 20), kFirstPlace, 10).object;
  m.Learn(Words(100, 120), {5, 5}, 11);
  SeeThrough(m, box, 20);
  // 9 of the box's words, 6 of the other's: 0.45 against 0.30, not three times as alike.
  const ObjectMemory::StepResult unsure = m.Learn(Join(Words(11, 20), Join(Words(100, 106), Words(200, 205))), kElsewhere, 30);
  EXPECT_NE(unsure.object, box);
  EXPECT_EQ(unsure.rule, ObjectMemory::JoinRule::kNew);
  EXPECT_TRUE(m.objects_.Missing(box));
}

// Issue 27's searcher: when a thing is seen gone and not found again, where may it be?
// Only what appeared since it was last in its place, most alike first; never what stood
// there all along, nor a thing that moves on its own.
TEST(ObjectMemory, WhereAGoneThingMayBeIsWhatAppearedSinceMostAlikeFirst) {
  ObjectMemory::Options nothing_joins_it = GoneObjectsJoinAt(0.9);  // the candidates stay apart
  nothing_joins_it.join.gone_ahead_likeness = 1.0;
  Memory m({}, nothing_joins_it);
  const ObjectId all_along = m.Learn(Join(Words(0, 6), Words(500, 520)), {8, 8}, 5).object;
  const ObjectId chair = m.Learn(Words(0, 40), kFirstPlace, 10).object;
  ASSERT_NE(chair, all_along);
  EXPECT_TRUE(m.objects_.WhereGoneMayBe(chair, 5).empty()) << "not known to be gone";
  SeeThrough(m, chair, 20);
  const ObjectId little = m.Learn(Join(Words(30, 34), Words(300, 336)), {6, 1}, 30).object;
  const ObjectId more = m.Learn(Join(Words(20, 32), Words(200, 228)), {1, 6}, 31).object;
  const ObjectId walker = m.Learn(Join(Words(10, 25), Words(400, 425)), {3, 3}, 32, true).object;
  ASSERT_EQ(std::set<ObjectId>({chair, all_along, little, more, walker}).size(), 5u);
  const std::vector<ObjectMemory::GoneCandidate> may_be = m.objects_.WhereGoneMayBe(chair, 5);
  ASSERT_EQ(may_be.size(), 2u);
  EXPECT_EQ(may_be[0].object, more);
  EXPECT_NEAR(may_be[0].likeness, 12.0 / 40.0, 1e-9);
  EXPECT_EQ(may_be[1].object, little);
  EXPECT_DOUBLE_EQ(may_be[1].appeared_at, 30.0);
  EXPECT_EQ(m.objects_.WhereGoneMayBe(chair, 1).size(), 1u);
}

// Found gone, below the bar: merged with what appeared since only when that is far more
// like it than the others that appeared.
TEST(ObjectMemory, AnObjectFoundGoneMergesBelowTheBarOnlyWithWhatIsFarAheadOfWhatElseAppeared) {
  for (const bool rival : {false, true}) {
    Memory m;
    const ObjectId box = m.Learn(Words(0, 20), kFirstPlace, 10).object;
    // 9 of its 20 words: 0.45, under the 0.5 a gone object needs.
    const ObjectId carried = m.Learn(Join(Words(11, 20), Words(200, 211)), kElsewhere, 30).object;
    ASSERT_NE(carried, box) << "not known to be gone yet";
    // A rival that appeared too, 6 of the box's words (0.30): not a third as alike.
    if (rival) {
      ASSERT_NE(m.Learn(Join(Words(0, 6), Words(300, 314)), {3, 8}, 31).object, box);
    }
    std::vector<ObjectEvent> events;
    for (int i = 0; i < ObjectMemory::Options{}.absence.scans_to_miss; ++i) {
      events = m.objects_.LookedAtPlace(box, PlaceLook::kSeenThrough, 40);
    }
    if (rival) {
      EXPECT_TRUE(events.empty()) << "two alike things appeared: not obvious";
      EXPECT_NE(m.objects_.Find(carried), m.objects_.Find(box));
    } else {
      EXPECT_THAT(Kinds(events), ElementsAre(ObjectEvent::Kind::kMerged, ObjectEvent::Kind::kMoved));
      EXPECT_EQ(m.objects_.Find(carried)->id, box);
      EXPECT_EQ(m.objects_.Find(box)->last->position, kElsewhere);
    }
  }
}

TEST(ObjectMemory, TheInvariantCheckNamesWhatIsBroken) {
  GraphClusterer learner(GraphClusterer::Options{});
  ObjectMemory objects({});
  LearnedObject owner;
  owner.id = 1;
  owner.models = {42};  // a model the learner does not have
  ASSERT_TRUE(objects.Restore(owner).ok());
  EXPECT_THAT(std::string(objects.CheckInvariants(learner.memory()).message()), HasSubstr("the learner forgot"));

  ObjectMemory named({});
  LearnedObject a, b;
  a.id = 1;
  a.label = "bin";
  b.id = 2;
  b.label = "bin";
  ASSERT_TRUE(named.Restore(a).ok());
  ASSERT_TRUE(named.Restore(b).ok());
  EXPECT_THAT(std::string(named.CheckInvariants(learner.memory()).message()), HasSubstr("\"bin\""));

  ObjectMemory looped({});
  a.label = b.label = "";
  a.merged_into = 2;
  b.merged_into = 1;
  ASSERT_TRUE(looped.Restore(a).ok());
  ASSERT_TRUE(looped.Restore(b).ok());
  EXPECT_THAT(std::string(looped.CheckInvariants(learner.memory()).message()), HasSubstr("lineage loops"));
  EXPECT_TRUE(ObjectMemory({}).CheckInvariants(learner.memory()).ok());
}

TEST(ObjectMemory, AThingSeenWhileTheGoneObjectWasStillThereIsAnotherThing) {
  Memory m({}, GoneObjectsJoinAt(0.1));
  const ObjectId beside = m.Learn(kSomewhatAlike, kElsewhere, 10).object;
  const ObjectId o = m.Learn(kSeenFirst, kFirstPlace, 20).object;
  SeeThrough(m, o, 40);
  EXPECT_TRUE(m.objects_.Missing(o));
  EXPECT_NE(m.objects_.Find(beside)->id, o) << "both existed at once";
  EXPECT_EQ(m.LiveObjects(), 2u);
}

TEST(ObjectMemory, AThingThatAppearedWhileTheGoneObjectsPlaceStillReturnedIsAnotherThing) {
  Memory m({}, GoneObjectsJoinAt(0.1));
  const ObjectId o = m.Learn(kSeenFirst, kFirstPlace, 10).object;
  const ObjectId appeared = m.Learn(kSomewhatAlike, kElsewhere, 30).object;
  m.objects_.LookedAtPlace(o, PlaceLook::kSomethingThere, 35);  // o was still there
  SeeThrough(m, o, 40);
  EXPECT_TRUE(m.objects_.Missing(o));
  EXPECT_NE(m.objects_.Find(appeared)->id, o);
}

TEST(ObjectMemory, AThingThatMovesOnItsOwnIsNeverCountedGone) {
  Memory m({}, GoneObjectsJoinAt(0.1));
  const ObjectId person = m.Learn(kSeenFirst, kFirstPlace, 10, /*moving=*/true).object;
  SeeThrough(m, person, 20);
  EXPECT_FALSE(m.objects_.Missing(person)) << "walking away is what it does";
  EXPECT_NE(m.Learn(kSomewhatAlike, kElsewhere, 30).object, person);
  // Nor is a moving thing taken for a static object that is gone.
  Memory n({}, GoneObjectsJoinAt(0.1));
  const ObjectId chair = n.Learn(kSeenFirst, kFirstPlace, 10).object;
  SeeThrough(n, chair, 20);
  EXPECT_NE(n.Learn(kSomewhatAlike, kElsewhere, 30, /*moving=*/true).object, chair);
}

// A person walking past the armchair, a little like it where it stands, is not the
// armchair (a still view as alike there would join it): what moves on its own joins only
// what moves on its own.
TEST(ObjectMemory, WhatWalksJoinsOnlyWhatMovesOnItsOwn) {
  Memory control({}, GoneObjectsJoinAt(0.1));
  const ObjectId armchair = control.Learn(kSeenFirst, kFirstPlace, 10).object;
  ASSERT_EQ(control.Learn(kSomewhatAlike, kFirstPlace, 20).object, armchair) << "a little alike, where it was";
  Memory m({}, GoneObjectsJoinAt(0.1));
  const ObjectId chair = m.Learn(kSeenFirst, kFirstPlace, 10).object;
  const ObjectId person = m.Learn(kSomewhatAlike, kFirstPlace, 20, /*moving=*/true).object;
  EXPECT_NE(person, chair);
  EXPECT_FALSE(m.objects_.MovesOnItsOwn(chair)) << "the walker did not make the chair walk";
  EXPECT_TRUE(m.objects_.MovesOnItsOwn(person));
  EXPECT_EQ(m.Learn(kSomewhatAlike, kFirstPlace, 30, /*moving=*/true).object, person);
}

// People are counted where and when they were seen, whatever object a track went to.
TEST(ObjectMemory, EveryTrackThatMovedOnItsOwnCountsAsPeopleSeen) {
  Memory m({}, GoneObjectsJoinAt(0.1));
  const double noon = 20000 * 86400.0 + 12 * 3600.0;
  m.Learn(kSeenFirst, {1, 1}, noon);
  m.Learn(kSeenFirst, {1, 1}, noon + 10, /*moving=*/true);
  m.Learn(kSomewhatAlike, {9, 1}, noon + 20, /*moving=*/true);
  const std::vector<PeopleCount> seen = m.objects_.people().Between(noon - 3600, noon + 3600, 10);
  ASSERT_EQ(seen.size(), 2u) << "two squares, the still thing not counted";
  EXPECT_EQ(seen[0].cell_x, 0);
  EXPECT_EQ(seen[0].sightings, 1);
  EXPECT_EQ(seen[1].cell_x, 2);
  EXPECT_TRUE(m.objects_.dirty().people);
}

// Each decision says which part of the rule made it, for clients and for semap-eval's
// judging of each part against the truth.
TEST(ObjectMemory, EachObservationSaysWhichPartOfTheRuleChoseItsObject) {
  using Rule = ObjectMemory::JoinRule;
  Memory m({}, GoneObjectsJoinAt(0.1));
  const ObjectMemory::StepResult first = m.Learn(Words(0, 40), {1, 1}, 10);
  EXPECT_EQ(first.rule, Rule::kNew);
  EXPECT_STREQ(ObjectMemory::JoinRuleName(first.rule), "new");
  EXPECT_EQ(m.Learn(Words(0, 40), {1.1, 1}, 20).rule, Rule::kIncluded);  // nothing new in it
  const ObjectMemory::StepResult here = m.Learn(Words(10, 50), {1, 1.1}, 30);
  EXPECT_EQ(here.object, first.object);
  EXPECT_EQ(here.rule, Rule::kHereAndAlike);
  const ObjectMemory::StepResult near = m.Learn(Words(45, 85), {1, 1}, 40);  // 5 words of 40 shared
  EXPECT_EQ(near.object, first.object);
  EXPECT_EQ(near.rule, Rule::kNear);
  const ObjectMemory::StepResult elsewhere = m.Learn(Words(20, 60), {6, 6}, 50);
  EXPECT_EQ(elsewhere.object, first.object);
  EXPECT_EQ(elsewhere.rule, Rule::kAlike);
  const ObjectId chair = m.Learn(Words(500, 520), {3, 3}, 60).object;
  SeeThrough(m, chair, 70);
  const ObjectMemory::StepResult gone = m.Learn(Words(517, 537), {8, 1}, 80);
  EXPECT_EQ(gone.object, chair);
  EXPECT_EQ(gone.rule, Rule::kGone);
}

GraphOfViews ColourWords(int from, int to) { return Words(from, to, DescriptorType::kColour); }

TEST(ObjectMemory, EachObservationListsTheObjectsItLookedMostLikeWithTheirLikeness) {
  Memory m;
  const ObjectId chair = m.Learn(Join(Words(0, 40), ColourWords(0, 10)), {1, 1}, 10).object;
  const ObjectId box = m.Learn(Words(100, 140), {5, 5}, 20).object;
  // 10 of the chair's 50 words, 5 of the box's 40; 5 of the chair's 10 colours.
  const GraphOfViews seen = Join(Join(Words(30, 70), Words(135, 140)), ColourWords(0, 5));
  const ObjectMemory::StepResult step = m.Learn(seen, {1.2, 1}, 30);
  ASSERT_EQ(step.candidates.size(), 2u);
  EXPECT_EQ(step.candidates[0].object, chair);
  EXPECT_NEAR(step.candidates[0].likeness, 15.0 / std::sqrt(50.0 * 50.0), 1e-9);
  EXPECT_NEAR(step.candidates[0].colour_likeness, 5.0 / std::sqrt(5.0 * 10.0), 1e-9);
  EXPECT_TRUE(step.candidates[0].where_it_was);
  EXPECT_EQ(step.candidates[1].object, box);
  EXPECT_NEAR(step.candidates[1].likeness, 5.0 / std::sqrt(50.0 * 40.0), 1e-9);
  EXPECT_EQ(step.candidates[1].colour_likeness, 0.0) << "the box has no colour words";
  EXPECT_FALSE(step.candidates[1].where_it_was) << "it was seen 5 m away";

  ObjectMemory::Options fewer;
  fewer.reported_candidates = 1;
  Memory one({}, fewer);
  one.Learn(Words(0, 40), {1, 1}, 10);
  one.Learn(Words(100, 140), {5, 5}, 20);
  EXPECT_EQ(one.Learn(seen, {1.2, 1}, 30).candidates.size(), 1u);
}

TEST(ObjectMemory, AnObjectWhoseObservationsAreAllForgottenGoesUnlessItHasAName) {
  GraphClusterer::Options learner;
  learner.max_singletons = 2;
  Memory m(learner);
  const ObjectId named = m.Learn(Words(0, 10)).object;
  const ObjectId unnamed = m.Learn(Words(100, 110)).object;
  ASSERT_TRUE(m.objects_.Label(named, "lamp", 1.0).ok());
  // Longer singletons push the two short ones out of the learner's memory.
  std::vector<ObjectEvent> events;
  for (int k = 0; k < 3; ++k) {
    const ObjectMemory::StepResult step = m.Learn(Words(1000 + 100 * k, 1050 + 100 * k));
    events.insert(events.end(), step.events.begin(), step.events.end());
  }
  EXPECT_EQ(m.objects_.Find(unnamed), nullptr);
  EXPECT_THAT(Kinds(events), testing::Contains(ObjectEvent::Kind::kForgotten));
  ASSERT_NE(m.objects_.Find(named), nullptr);
  EXPECT_TRUE(m.objects_.Find(named)->models.empty());
  EXPECT_EQ(m.objects_.Find(named)->label, "lamp");
}

TEST(ObjectMemory, NamesArePrintableTextOfAtMost128Characters) {
  Memory m;
  const ObjectId o = m.Learn(Words(0, 10)).object;
  EXPECT_EQ(m.objects_.Label(o, std::string(129, 'a'), 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(m.objects_.Label(o, std::string(129, 'a'), 0).status().message()),
              HasSubstr("at most 128"));
  EXPECT_EQ(m.objects_.Label(o, "bad\nname", 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(m.objects_.Label(o, "\xff\xfe", 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(m.objects_.Label(o + 100, "x", 0).status().code(), absl::StatusCode::kNotFound);
  // 128 characters of two bytes each are fine; white space around a name is dropped.
  std::string accented;
  for (int i = 0; i < 128; ++i) accented += "\xc3\xa9";
  EXPECT_TRUE(m.objects_.Label(o, accented, 0).ok());
  ASSERT_TRUE(m.objects_.Label(o, "  red armchair ", 0).ok());
  EXPECT_EQ(m.objects_.Find(o)->label, "red armchair");
  ASSERT_TRUE(m.objects_.Label(o, "", 0).ok());
  EXPECT_EQ(m.objects_.Find(o)->label, "");
  EXPECT_EQ(m.objects_.FindByLabel("red armchair"), nullptr);
}

TEST(ObjectMemory, ARestoredMemoryGoesOnAsTheOriginal) {
  Memory original;
  for (int k = 0; k < 6; ++k) original.Learn(Words(k * 50, k * 50 + 20), {double(k), 0}, k);
  ASSERT_TRUE(original.objects_.Label(original.objects_.objects().begin()->first, "first", 0).ok());
  Memory restored;
  restored.learner_.mutable_memory() = original.learner_.memory();
  for (const auto& [id, object] : original.objects_.objects()) ASSERT_TRUE(restored.objects_.Restore(object).ok());
  restored.objects_.RestoreNextId(original.objects_.next_id());
  restored.objects_.RebuildIndex(restored.learner_.memory());
  for (Memory* m : {&original, &restored}) m->Learn(Join(Words(0, 20), Words(50, 70)), {0, 0}, 10);
  ASSERT_EQ(original.objects_.objects().size(), restored.objects_.objects().size());
  for (const auto& [id, object] : original.objects_.objects()) {
    const LearnedObject& other = restored.objects_.objects().at(id);
    EXPECT_EQ(other.models, object.models);
    EXPECT_EQ(other.label, object.label);
    EXPECT_EQ(other.merged_into, object.merged_into);
  }
  EXPECT_FALSE(restored.objects_.Restore(original.objects_.objects().begin()->second).ok()) << "twice";
}

}  // namespace
}  // namespace semap
