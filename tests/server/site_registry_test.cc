#include "server/site_registry.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "robot-agent/sim/room_scenario.h"
#include "robot-agent/sim/scenario.h"
#include "tests/support/temp_dir.h"

namespace semap::server {
namespace {

std::vector<SensorFrame> RoomFrames(int n, const std::string& site = "lab") {
  sim::RoomScenario room;
  room.frames = n;
  return sim::RoomFrames(room, site, "run");
}

TEST(SiteRegistry, UnknownSitesAreNotFoundAndBadResolutionsRefused) {
  auto db = storage::Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  SiteRegistry registry(**db, SiteRegistry::Options{});
  EXPECT_EQ(registry.Ingest(RoomFrames(1)[0]).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(registry.CreateSite("lab", "", 5.0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(registry.CreateSite("a b", "", 0.0).status().code(), absl::StatusCode::kInvalidArgument);
  absl::StatusOr<storage::SiteRecord> created = registry.CreateSite("lab", "", 0.0);
  ASSERT_TRUE(created.ok());
  EXPECT_DOUBLE_EQ(created->resolution_m, 0.05);  // thesis 3.4.2 default
  EXPECT_EQ(registry.CreateSite("lab", "", 0.0).status().code(), absl::StatusCode::kAlreadyExists);
}

TEST(SiteRegistry, StoresInBatchesAndReportsWhatIsDurable) {
  auto db = storage::Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  SiteRegistry::Options options;
  options.flush_every_frames = 4;
  SiteRegistry registry(**db, options);
  ASSERT_TRUE(registry.CreateSite("lab", "", 0.0).ok());
  std::vector<uint64_t> durable;
  for (const SensorFrame& frame : RoomFrames(10)) {
    absl::StatusOr<IngestResult> result = registry.Ingest(frame);
    ASSERT_TRUE(result.ok()) << result.status();
    durable.push_back(result->durable_sequence);
  }
  EXPECT_EQ(durable, (std::vector<uint64_t>{0, 0, 0, 4, 4, 4, 4, 8, 8, 8}));

  // A second registry on the same database sees what was stored: frames 1 to 8.
  SiteRegistry reopened(**db, options);
  std::size_t stored_cells = 0;
  ASSERT_TRUE(reopened.ReadSite("lab", [&](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_EQ(p.sessions().at("run").last_sequence, 8u);
    stored_cells = p.grid().ObservedCellCount();
    return absl::OkStatus();
  }).ok());
  EXPECT_GT(stored_cells, 0u);

  ASSERT_TRUE(registry.Flush("lab").ok());
  SiteRegistry after_flush(**db, options);
  ASSERT_TRUE(after_flush.ReadSite("lab", [&](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_EQ(p.sessions().at("run").last_sequence, 10u);
    EXPECT_GE(p.grid().ObservedCellCount(), stored_cells);
    return absl::OkStatus();
  }).ok());
}

TEST(SiteRegistry, StoresTheSitesDictionariesAndLearnerAndRestoresThemExactly) {
  auto db = storage::Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  SiteRegistry::Options options;
  options.flush_every_frames = 50;
  SiteRegistry registry(**db, options);
  ASSERT_TRUE(registry.CreateSite("sim", "", 0.0).ok());
  sim::ScenarioOptions scenario;
  scenario.kind = sim::ScenarioKind::kExploration;
  scenario.laser_rate_hz = 8.0;
  auto runner = *sim::ScenarioRunner::Create(scenario);
  for (int i = 0; i < 400; ++i) {
    std::optional<sim::SimFrame> f = runner->Next();
    ASSERT_TRUE(f.has_value());
    ASSERT_TRUE(registry.Ingest(f->frame).ok());
  }
  ASSERT_TRUE(registry.Flush("sim").ok());
  std::vector<std::vector<std::vector<float>>> words;  // per dictionary, per word
  ClusterMemory learned;
  ASSERT_TRUE(registry.ReadSite("sim", [&](const storage::SiteRecord&, const SitePipeline& p) {
    learned = p.learner_memory();
    for (const OnlineDictionary* d : p.vocabulary().dictionaries()) {
      auto& copy = words.emplace_back();
      for (std::size_t w = 0; w < d->size(); ++w) copy.push_back(d->word(static_cast<int32_t>(w)));
    }
    return absl::OkStatus();
  }).ok());
  ASSERT_EQ(words.size(), 2u);
  EXPECT_GT(words[0].size(), 3u) << "the exploration's tracks should have made TLD words";
  EXPECT_GT(words[1].size(), 3u) << "...and size words";
  EXPECT_GT(learned.models().size(), 2u) << "the exploration's ended tracks should have been learned";
  SiteRegistry reopened(**db, options);
  ASSERT_TRUE(reopened.ReadSite("sim", [&](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_TRUE(p.learner_memory() == learned) << "the learner's memory did not come back as it was";
    const std::vector<const OnlineDictionary*> restored = p.vocabulary().dictionaries();
    for (std::size_t k = 0; k < restored.size(); ++k) {
      EXPECT_EQ(restored[k]->size(), words[k].size());
      for (std::size_t w = 0; w < std::min(words[k].size(), restored[k]->size()); ++w) {
        EXPECT_EQ(restored[k]->word(static_cast<int32_t>(w)), words[k][w]);
      }
    }
    return absl::OkStatus();
  }).ok());
}

TEST(SiteRegistry, ADeletedSiteRefusesFurtherFrames) {
  auto db = storage::Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  SiteRegistry registry(**db, SiteRegistry::Options{});
  ASSERT_TRUE(registry.CreateSite("lab", "", 0.0).ok());
  std::vector<SensorFrame> frames = RoomFrames(2);
  ASSERT_TRUE(registry.Ingest(frames[0]).ok());
  ASSERT_TRUE(registry.DeleteSite("lab").ok());
  EXPECT_EQ(registry.Ingest(frames[1]).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(registry.DeleteSite("lab").code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(registry.ListSites()->empty());
}

}  // namespace
}  // namespace semap::server
