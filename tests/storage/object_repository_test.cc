// Objects, their names, lineage, models, places and sightings survive a restart; a
// version 3 database (objects were the learner's clusters) migrates to objects.

#include "storage/object_repository.h"

#include <gtest/gtest.h>

#include "core/learning/graph_clusterer.h"
#include "core/memory/object_learning.h"
#include "storage/learner_repository.h"
#include "storage/migrations.h"
#include "storage/site_repository.h"
#include "tests/support/temp_dir.h"

namespace semap::storage {
namespace {

GraphOfViews Words(int from, int to) {
  GraphOfViews g;
  for (int i = from; i < to; ++i) g.AddNode({DescriptorType::kTld, i});
  return g;
}

// A sighting of session "run" at `at`, at server time `now`.
ObjectMemory::Where SeenAt(const Eigen::Vector2d& at, double now) {
  ObjectMemory::Where where;
  where.known = true;
  where.position = at;
  where.now = now;
  where.session_id = "run";
  return where;
}

struct Site {
  GraphClusterer learner{GraphClusterer::Options{}};
  ObjectMemory objects{ObjectMemory::Options{}};

  void Learn(const GraphOfViews& graph, Eigen::Vector2d at, double now) { Learn(graph, SeenAt(at, now)); }

  // One learning step, booked where `where` says; the object it ended in.
  ObjectId Learn(const GraphOfViews& graph, const ObjectMemory::Where& where) {
    Observation o;
    o.graph = graph;
    o.length = static_cast<double>(graph.size());
    const auto before = objects.Recognise(graph);
    const LearnResult learned = learner.Learn(o);
    return objects.Apply(learned, before, learner.memory(), where).object;
  }
};

// An empty in-memory database with the site "lab"; null if either fails.
std::unique_ptr<Database> LabDatabase() {
  absl::StatusOr<std::unique_ptr<Database>> opened = Database::OpenInMemory();
  if (!opened.ok() || !SiteRepository(**opened).Create({"lab", "", 0.05, 0}).ok()) return nullptr;
  return std::move(*opened);
}

absl::Status Store(Database& db, Site& site) {
  absl::Status s = db.WriteTransaction([&]() -> absl::Status {
    if (absl::Status l = LearnerRepository(db).Save("lab", "graph", site.learner.memory(), 0); !l.ok()) return l;
    return ObjectRepository(db).Save("lab", site.objects);
  });
  if (s.ok()) site.objects.ClearDirty();
  return s;
}

TEST(ObjectRepository, ObjectsComeBackAsTheyWereAfterNamesMergesAndMoves) {
  const std::unique_ptr<Database> opened = LabDatabase();
  ASSERT_NE(opened, nullptr);
  Database& db = *opened;
  Site site;
  for (int k = 0; k < 8; ++k) {
    site.Learn(Words((k % 3) * 100, (k % 3) * 100 + 30), {double(k), 0.5 * k}, 10.0 * k);
    ASSERT_TRUE(Store(db, site).ok());
  }
  const ObjectId first = site.objects.objects().begin()->first;
  ASSERT_TRUE(site.objects.Label(first, "trash bin", 100).ok());
  site.Learn(Words(0, 30), {9, 9}, 110);  // the bin again, moved
  site.Learn(Union(Words(100, 130), Words(200, 230)), {3, 3}, 120);  // links the other two
  ASSERT_TRUE(Store(db, site).ok());

  ObjectMemory loaded{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", loaded).ok());
  EXPECT_EQ(loaded.next_id(), site.objects.next_id());
  ASSERT_EQ(loaded.objects().size(), site.objects.objects().size());
  for (const auto& [id, o] : site.objects.objects()) {
    const LearnedObject& back = loaded.objects().at(id);
    EXPECT_EQ(back.label, o.label) << id;
    EXPECT_EQ(back.merged_into, o.merged_into) << id;
    EXPECT_EQ(back.models, o.models) << id;
    EXPECT_EQ(back.sighting_count, o.sighting_count) << id;
    EXPECT_EQ(back.places.size(), o.places.size()) << id;
    EXPECT_EQ(back.recent.size(), o.recent.size()) << id;
    ASSERT_EQ(back.last.has_value(), o.last.has_value()) << id;
    if (o.last) {
      EXPECT_EQ(back.last->position, o.last->position) << id;
    }
  }
  EXPECT_EQ(loaded.FindByLabel("trash bin")->id, first);
  EXPECT_EQ(loaded.Find(first)->last->position, Eigen::Vector2d(9, 9));
  // The history of a merged object is its keeper's, newest first.
  const ObjectId keeper = loaded.Find(site.objects.OwnerOf(site.learner.memory().models().rbegin()->first))->id;
  absl::StatusOr<std::vector<ObjectSighting>> history = ObjectRepository(db).Sightings("lab", keeper, 100);
  ASSERT_TRUE(history.ok());
  EXPECT_EQ(history->size(), site.objects.Find(keeper)->sighting_count);
  for (std::size_t k = 1; k < history->size(); ++k) EXPECT_GE((*history)[k - 1].seen_at, (*history)[k].seen_at);
}

// An object scans found gone stays gone after a restart (WhereIs gives its last place
// confidence 0), until it is seen again; one that moves on its own is never counted gone.
TEST(ObjectRepository, AnObjectSeenGoneIsStillGoneAfterARestart) {
  const std::unique_ptr<Database> opened = LabDatabase();
  ASSERT_NE(opened, nullptr);
  Database& db = *opened;
  Site site;
  site.Learn(Words(0, 30), {1, 1}, 10);
  site.Learn(Words(100, 130), {4, 1}, 20);
  const ObjectId chair = site.objects.OwnerOf(site.learner.memory().models().begin()->first);
  for (int i = 0; i < ObjectMemory::Options{}.absence.scans_to_miss; ++i) {
    site.objects.LookedAtPlace(chair, PlaceLook::kSeenThrough, 30);
  }
  ASSERT_TRUE(site.objects.Missing(chair));
  ASSERT_TRUE(Store(db, site).ok());

  ObjectMemory loaded{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", loaded).ok());
  EXPECT_TRUE(loaded.Missing(chair));
  EXPECT_EQ(loaded.Find(chair)->seen_gone_at, 30.0);
  for (const auto& [id, o] : loaded.objects()) {
    if (id != chair) {
      EXPECT_FALSE(loaded.Missing(id)) << id;
    }
  }

  site.Learn(Words(0, 30), {1.1, 1}, 40);  // back where it was
  ASSERT_FALSE(site.objects.Missing(chair));
  ASSERT_TRUE(Store(db, site).ok());
  ObjectMemory again{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", again).ok());
  EXPECT_FALSE(again.Missing(chair));
}

TEST(ObjectRepository, TheSidesAnObjectWasSeenFromAreStillKnownAfterARestart) {
  const std::unique_ptr<Database> opened = LabDatabase();
  ASSERT_NE(opened, nullptr);
  Database& db = *opened;
  Site site;
  ObjectMemory::Where where = SeenAt({2, 2}, 10);
  where.seen_from = 0b100000000111;  // bearings of 330 to 90 degrees, through the east
  const ObjectId chair = site.Learn(Words(0, 30), where);
  ASSERT_TRUE(Store(db, site).ok());
  ObjectMemory loaded{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", loaded).ok());
  ASSERT_NE(loaded.Find(chair), nullptr);
  EXPECT_EQ(loaded.Find(chair)->seen_from, 0b100000000111u);
}

// Where a camera saw a thing stand (a mug on a table) is still known after a restart: in
// its last sighting and in its stored sightings; a thing only the laser saw has none.
TEST(ObjectRepository, WhatAThingStoodOnIsStillKnownAfterARestart) {
  const std::unique_ptr<Database> opened = LabDatabase();
  ASSERT_NE(opened, nullptr);
  Database& db = *opened;
  Site site;
  ObjectMemory::Where where = SeenAt({2, 2}, 10);
  where.standing = {true, 0.77f, 0.89f, Support::kSurface, 0.76f};
  const ObjectId mug = site.Learn(Words(0, 30), where);
  where.position = {5, 1};
  where.standing = {};
  const ObjectId chair = site.Learn(Words(100, 130), where);
  ASSERT_TRUE(Store(db, site).ok());
  ObjectMemory loaded{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", loaded).ok());
  ASSERT_NE(loaded.Find(mug), nullptr);
  ASSERT_TRUE(loaded.Find(mug)->last.has_value());
  const Standing expected{true, 0.77f, 0.89f, Support::kSurface, 0.76f};
  EXPECT_EQ(loaded.Find(mug)->last->standing, expected);
  absl::StatusOr<std::vector<ObjectSighting>> stored = ObjectRepository(db).Sightings("lab", mug, 10);
  ASSERT_TRUE(stored.ok()) << stored.status();
  ASSERT_EQ(stored->size(), 1u);
  EXPECT_EQ(stored->front().standing, expected);
  ASSERT_NE(loaded.Find(chair), nullptr);
  EXPECT_FALSE(loaded.Find(chair)->last->standing.known);
}

// Refining with hindsight split an object seen in two places in one tour: after a
// restart the two are still held apart, and each one's stored sightings are its own.
TEST(ObjectRepository, ObjectsARefinementSplitStayApartAndKeepTheirOwnSightings) {
  const std::unique_ptr<Database> opened = LabDatabase();
  ASSERT_NE(opened, nullptr);
  Database& db = *opened;
  ObjectLearning learning({});
  uint64_t track = 0;
  auto see = [&](const std::string& session, const GraphOfViews& graph, Eigen::Vector2d at) {
    ObjectMemory::Where where;
    where.known = true;
    where.position = at;
    where.now = static_cast<double>(++track);
    where.session_id = session;
    where.track_id = track;
    Observation o;
    o.graph = graph;
    o.length = static_cast<double>(graph.size());
    return learning.Learn(o, where).object.object;
  };
  auto store = [&]() {
    absl::Status s = db.WriteTransaction([&]() -> absl::Status {
      if (absl::Status l = LearnerRepository(db).Save("lab", "graph", learning.learner_memory(), 0); !l.ok()) return l;
      return ObjectRepository(db).Save("lab", learning.objects());
    });
    learning.mutable_objects().ClearDirty();
    return s;
  };
  const ObjectId chair = see("day1", Words(0, 20), {0, 0});
  ASSERT_EQ(see("day1", Union(Words(0, 18), Words(200, 204)), {5, 0}), chair);
  see("day2", Union(Words(0, 19), Words(300, 301)), {0, 0});
  ASSERT_TRUE(store().ok());
  const RefineResult refined = learning.Refine(100);
  ASSERT_EQ(refined.parts_split_off, 1u);
  const ObjectId part = refined.events.front().object;
  ASSERT_TRUE(store().ok());

  absl::StatusOr<LearnerRepository::Loaded> learner = LearnerRepository(db).Load("lab");
  ASSERT_TRUE(learner.ok()) << learner.status();
  ObjectMemory loaded{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", loaded).ok());
  loaded.RebuildIndex(learner->memory);
  EXPECT_TRUE(loaded.HeldApart(chair, part));
  EXPECT_TRUE(loaded.CheckInvariants(learner->memory).ok()) << loaded.CheckInvariants(learner->memory);
  absl::StatusOr<std::vector<ObjectSighting>> of_part = ObjectRepository(db).Sightings("lab", part, 10);
  absl::StatusOr<std::vector<ObjectSighting>> of_chair = ObjectRepository(db).Sightings("lab", chair, 10);
  ASSERT_TRUE(of_part.ok() && of_chair.ok());
  ASSERT_EQ(of_part->size(), 1u);
  EXPECT_EQ(of_part->front().track_id, 2u);
  EXPECT_EQ(of_chair->size(), 2u);
  for (const ObjectSighting& s : *of_chair) EXPECT_NE(s.track_id, 2u);
}

TEST(ObjectRepository, AnObjectThatMovesOnItsOwnIsRememberedAsSuch) {
  const std::unique_ptr<Database> opened = LabDatabase();
  ASSERT_NE(opened, nullptr);
  Database& db = *opened;
  Site site;
  ObjectMemory::Where where;
  where.known = true;
  where.moving = true;
  where.position = {2, 2};
  where.now = 10;
  const ObjectId person = site.Learn(Words(0, 30), where);
  ASSERT_TRUE(Store(db, site).ok());
  ObjectMemory loaded{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", loaded).ok());
  EXPECT_TRUE(loaded.MovesOnItsOwn(person));
  for (int i = 0; i < 2 * ObjectMemory::Options{}.absence.scans_to_miss; ++i) {
    loaded.LookedAtPlace(person, PlaceLook::kSeenThrough, 20);
  }
  EXPECT_FALSE(loaded.Missing(person));
}

// Sightings of people per square and hour survive a restart, and hours dropped for age
// are gone from the file too.
TEST(ObjectRepository, PeopleCountsAreStoredAndWhatAgeDroppedIsDeleted) {
  const std::unique_ptr<Database> opened = LabDatabase();
  ASSERT_NE(opened, nullptr);
  Database& db = *opened;
  Site site;
  const double noon = 20000 * 86400.0 + 12 * 3600.0;
  ObjectMemory::Where where;
  where.known = true;
  where.moving = true;
  where.position = {2, 2};
  where.now = noon;
  site.Learn(Words(0, 30), where);
  where.now = noon + 60;
  site.Learn(Words(0, 30), where);
  ASSERT_TRUE(Store(db, site).ok());
  ObjectMemory loaded{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", loaded).ok());
  std::vector<PeopleCount> counts = loaded.people().Between(noon, noon + 1, 10);
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts.front().sightings, 2);
  // A sighting more than the kept days later drops the old hour, in memory and in the file.
  where.now = noon + ObjectMemory::Options{}.people.keep_s + 7200;
  site.Learn(Words(0, 30), where);
  ASSERT_TRUE(Store(db, site).ok());
  ObjectMemory again{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(db).Load("lab", again).ok());
  EXPECT_TRUE(again.people().Between(noon, noon + 1, 10).empty());
  EXPECT_EQ(again.people().size(), 1u);
}

TEST(ObjectRepository, AVersion3DatabaseMigratesEachClusterToAnObjectOwningItsModels) {
  testing::TempDir dir;
  const std::string path = dir.File("v3.db");
  Site site;
  for (int k = 0; k < 6; ++k) site.Learn(Words((k % 2) * 100, (k % 2) * 100 + 20), {0, 0}, k);
  {
    absl::StatusOr<std::unique_ptr<Database>> db = Database::OpenUnmigrated(path);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(Migrate(**db, 3).ok());
    ASSERT_TRUE((*db)->Execute("INSERT INTO sites (site_id, resolution_m, created_at) VALUES ('lab', 0.05, 0)").ok());
    // The v3 learner wrote clusters into `objects` and `object_members`.
    ASSERT_TRUE((*db)->WriteTransaction([&]() -> absl::Status {
      for (const auto& [id, model] : site.learner.memory().models()) {
        absl::Status s = (*db)->Execute(absl::StrCat(
            "INSERT INTO observations (site_id, session_id, track_id, started_at, ended_at, view_count, model, "
            "model_id) VALUES ('lab', 'run', 1, 0, 0, 1, x'', ", id, ")"));
        if (!s.ok()) return s;
      }
      for (const auto& [id, cluster] : site.learner.memory().clusters()) {
        absl::Status s = (*db)->Execute(
            absl::StrCat("INSERT INTO objects (site_id, created_at, cluster_id) VALUES ('lab', 5, ", id, ")"));
        if (!s.ok()) return s;
        for (ModelId m : cluster.members) {
          s = (*db)->Execute(absl::StrCat(
              "INSERT INTO object_members SELECT o.observation_id, c.object_id FROM observations o, objects c "
              "WHERE o.model_id = ", m, " AND c.cluster_id = ", id));
          if (!s.ok()) return s;
        }
      }
      return absl::OkStatus();
    }).ok());
  }
  absl::StatusOr<std::unique_ptr<Database>> db = Database::Open(path);
  ASSERT_TRUE(db.ok()) << db.status();
  ObjectMemory migrated{ObjectMemory::Options{}};
  ASSERT_TRUE(ObjectRepository(**db).Load("lab", migrated).ok());
  ASSERT_EQ(migrated.objects().size(), site.learner.memory().clusters().size());
  for (const auto& [id, cluster] : site.learner.memory().clusters()) {
    ASSERT_NE(migrated.Find(id), nullptr) << "cluster " << id << " keeps its number as an object id";
    EXPECT_EQ(migrated.Find(id)->models, cluster.members);
  }
  EXPECT_GT(migrated.next_id(), site.learner.memory().clusters().rbegin()->first);
}

}  // namespace
}  // namespace semap::storage
