// The learner's memory through SQLite: saved after every step, a restarted learner ends
// exactly where an uninterrupted one does.

#include "storage/learner_repository.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "core/learning/graph_clusterer.h"
#include "eval/clustering_simulation.h"
#include "storage/site_repository.h"
#include "tests/support/temp_dir.h"

namespace semap::storage {
namespace {

std::vector<eval::SimulatedModel> Models(int n) {
  eval::ClusteringSimulationOptions options;
  options.objects = 8;
  options.models = n;
  options.seed = 3;
  std::vector<eval::SimulatedModel> models = eval::SimulateModels(options);
  // Where and when each was made, as refining with hindsight needs after a restart.
  for (std::size_t i = 0; i < models.size(); ++i) {
    Observation& o = models[i].observation;
    o.placed = i % 5 != 0;
    o.position = {0.25 * static_cast<double>(i % 7), -1.5 * static_cast<double>(i % 3)};
    o.learned_at = 1000.0 + static_cast<double>(i);
    o.seen_from = static_cast<uint32_t>(i % 4096);
    if (i % 3 == 0) {  // a camera saw it stand: on a table, or on the floor
      const bool on_table = i % 2 == 0;
      o.standing = {true, on_table ? 0.77f : 0.0f, on_table ? 0.89f : 0.45f,
                    on_table ? Support::kSurface : Support::kFloor, on_table ? 0.76f : 0.0f};
    }
    o.session_id = "day" + std::to_string(i / 40);
    o.track_id = i;
  }
  return models;
}

GraphClusterer::Options Learner() {
  GraphClusterer::Options options = GraphClusterer::Options::Consolidating();
  options.max_singletons = 8;
  return options;
}

std::unique_ptr<Database> Open(const std::string& path) {
  auto db = Database::Open(path);
  EXPECT_TRUE(db.ok()) << db.status();
  return std::move(*db);
}

// The resumed memory equals the uninterrupted one model by model, each with where it was
// made and the parts its unions were made of.
TEST(LearnerRepository, AResumedLearnerEndsInTheSameStateAsAnUninterruptedOne) {
  const std::vector<eval::SimulatedModel> models = Models(240);
  ::semap::testing::TempDir dir;
  const std::string path = dir.File("data");
  {
    auto db = Open(path);
    ASSERT_TRUE(SiteRepository(*db).Create({"lab", "", 0.05, 0}).ok());
  }
  GraphClusterer uninterrupted(Learner());
  for (const auto& m : models) uninterrupted.Learn(m.observation);

  {
    auto db = Open(path);
    LearnerRepository repo(*db);
    GraphClusterer learner(Learner());
    for (std::size_t i = 0; i < 150; ++i) {
      learner.Learn(models[i].observation);
      ASSERT_TRUE(repo.Save("lab", "graph", learner.memory(), 1.0).ok()) << "step " << i;
    }
  }  // the process "stops"
  auto db = Open(path);
  LearnerRepository repo(*db);
  absl::StatusOr<LearnerRepository::Loaded> loaded = repo.Load("lab");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->clusterer, "graph");
  GraphClusterer resumed(Learner());
  resumed.mutable_memory() = std::move(loaded->memory);
  for (std::size_t i = 150; i < models.size(); ++i) {
    resumed.Learn(models[i].observation);
    ASSERT_TRUE(repo.Save("lab", "graph", resumed.memory(), 2.0).ok());
  }
  EXPECT_TRUE(resumed.memory() == uninterrupted.memory());
  EXPECT_GT(resumed.memory().clusters().size(), 2u);
  const auto& kept = resumed.memory().models();
  EXPECT_TRUE(std::any_of(kept.begin(), kept.end(), [](const auto& m) { return m.second.parts.size() > 1; }))
      << "the consolidating learner made unions, and they came back with their parts";
  EXPECT_GT(resumed.memory().EdgeCount(), 0u);
  // And what is stored is that state.
  absl::StatusOr<LearnerRepository::Loaded> final = repo.Load("lab");
  ASSERT_TRUE(final.ok()) << final.status();
  EXPECT_TRUE(final->memory == uninterrupted.memory());
}

TEST(LearnerRepository, AnEmptySiteLoadsEmptyAndAClusterKeepsItsRowAcrossSaves) {
  auto opened = Database::OpenInMemory();
  ASSERT_TRUE(opened.ok());
  Database& db = **opened;
  ASSERT_TRUE(SiteRepository(db).Create({"lab", "", 0.05, 0}).ok());
  LearnerRepository repo(db);
  absl::StatusOr<LearnerRepository::Loaded> empty = repo.Load("lab");
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->clusterer.empty());
  EXPECT_TRUE(empty->memory.models().empty());

  GraphClusterer learner(Learner());
  const std::vector<eval::SimulatedModel> models = Models(60);
  const LearnResult first = learner.Learn(models[0].observation);
  ASSERT_TRUE(repo.Save("lab", "graph", learner.memory(), 1.0).ok());
  auto row_of_first = [&]() -> int64_t {
    int64_t row = -1;
    EXPECT_TRUE(db.ReadTransaction([&]() -> absl::Status {
      absl::StatusOr<Statement> select = db.Prepare("SELECT cluster_row FROM clusters WHERE cluster_id = ?");
      if (!select.ok()) return select.status();
      select->Bind(1, static_cast<int64_t>(first.cluster));
      absl::StatusOr<bool> found = select->Step();
      if (!found.ok()) return found.status();
      if (*found) row = select->ColumnInt(0);
      return absl::OkStatus();
    }).ok());
    return row;
  };
  const int64_t row = row_of_first();
  ASSERT_GT(row, 0);
  for (std::size_t i = 1; i < models.size(); ++i) {
    learner.Learn(models[i].observation);
    ASSERT_TRUE(repo.Save("lab", "graph", learner.memory(), 1.0).ok());
  }
  // A cluster is stored under one row for as long as the learner keeps it, and not after.
  EXPECT_EQ(row_of_first(), learner.memory().clusters().contains(first.cluster) ? row : -1);
}

TEST(LearnerRepository, ACorruptModelIsReportedAsDataLoss) {
  auto opened = Database::OpenInMemory();
  ASSERT_TRUE(opened.ok());
  Database& db = **opened;
  ASSERT_TRUE(SiteRepository(db).Create({"lab", "", 0.05, 0}).ok());
  LearnerRepository repo(db);
  GraphClusterer learner(Learner());
  for (const auto& m : Models(20)) learner.Learn(m.observation);
  ASSERT_TRUE(repo.Save("lab", "graph", learner.memory(), 1.0).ok());
  ASSERT_TRUE(db.WriteTransaction([&] { return db.Execute("UPDATE observations SET model = x'00010203'"); }).ok());
  absl::StatusOr<LearnerRepository::Loaded> loaded = repo.Load("lab");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(loaded.status().message().find("model"), std::string::npos) << loaded.status();
}

}  // namespace
}  // namespace semap::storage
