#include "server/site_registry.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <future>
#include <thread>
#include <map>
#include <string>

#include <gmock/gmock.h>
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

// The exploration scenario's first frames at 8 Hz: long enough for learning steps.
std::vector<SensorFrame> ExplorationFrames(int n) {
  sim::ScenarioOptions scenario;
  scenario.kind = sim::ScenarioKind::kExploration;
  scenario.laser_rate_hz = 8.0;
  auto runner = *sim::ScenarioRunner::Create(scenario);
  std::vector<SensorFrame> frames;
  for (int i = 0; i < n; ++i) frames.push_back(runner->Next()->frame);
  return frames;
}

TEST(SiteRegistry, UnknownSitesAreNotFoundAndBadResolutionsRefused) {
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry registry(**sites, SiteRegistry::Options{});
  EXPECT_EQ(registry.Ingest(RoomFrames(1)[0]).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(registry.CreateSite("lab", "", 5.0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(registry.CreateSite("a b", "", 0.0).status().code(), absl::StatusCode::kInvalidArgument);
  absl::StatusOr<storage::SiteRecord> created = registry.CreateSite("lab", "", 0.0);
  ASSERT_TRUE(created.ok());
  EXPECT_DOUBLE_EQ(created->resolution_m, 0.05);  // thesis 3.4.2 default
  EXPECT_EQ(registry.CreateSite("lab", "", 0.0).status().code(), absl::StatusCode::kAlreadyExists);
}

TEST(SiteRegistry, StoresInBatchesAndReportsWhatIsDurable) {
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry::Options options;
  options.flush_every_frames = 4;
  SiteRegistry registry(**sites, options);
  ASSERT_TRUE(registry.CreateSite("lab", "", 0.0).ok());
  std::vector<uint64_t> durable;
  for (const SensorFrame& frame : RoomFrames(10)) {
    absl::StatusOr<IngestResult> result = registry.Ingest(frame);
    ASSERT_TRUE(result.ok()) << result.status();
    durable.push_back(result->durable.sequence);
  }
  EXPECT_EQ(durable, (std::vector<uint64_t>{0, 0, 0, 4, 4, 4, 4, 8, 8, 8}));

  // A second registry on the same database sees what was stored: frames 1 to 8.
  SiteRegistry reopened(**sites, options);
  std::size_t stored_cells = 0;
  ASSERT_TRUE(reopened.ReadSite("lab", [&](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_EQ(p.sessions().at("run").last_sequence, 8u);
    stored_cells = p.grid().ObservedCellCount();
    return absl::OkStatus();
  }).ok());
  EXPECT_GT(stored_cells, 0u);

  ASSERT_TRUE(registry.Flush("lab").ok());
  SiteRegistry after_flush(**sites, options);
  ASSERT_TRUE(after_flush.ReadSite("lab", [&](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_EQ(p.sessions().at("run").last_sequence, 10u);
    EXPECT_GE(p.grid().ObservedCellCount(), stored_cells);
    return absl::OkStatus();
  }).ok());
}

// The batch is counted in one session's frames: a site of two robots stores when one of
// them has sent a batch, not every batch of the site's frames (a site of five robots at 40
// Hz stored ten times a second), and every robot's frames stay durable within a batch of
// its own.
TEST(SiteRegistry, StoresWhenOneSessionHasSentABatchNotAtEveryBatchOfTheSitesFrames) {
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry::Options options;
  options.flush_every_frames = 4;
  SiteRegistry registry(**sites, options);
  ASSERT_TRUE(registry.CreateSite("lab", "", 0.0).ok());
  const std::vector<SensorFrame> first = RoomFrames(10);
  std::vector<SensorFrame> second = first;
  for (SensorFrame& f : second) f.session_id = f.robot_id = "second";
  std::vector<uint64_t> first_durable, second_durable;
  for (std::size_t i = 0; i < first.size(); ++i) {  // the two robots' frames in turn
    absl::StatusOr<IngestResult> a = registry.Ingest(first[i]);
    ASSERT_TRUE(a.ok()) << a.status();
    absl::StatusOr<IngestResult> b = registry.Ingest(second[i]);
    ASSERT_TRUE(b.ok()) << b.status();
    first_durable.push_back(a->durable.sequence);
    second_durable.push_back(b->durable.sequence);
  }
  // Counted over the site, the fourth frame (the second robot's 2nd) would have stored,
  // and every fourth of the site's frames after it. Counted by session, the first robot's 4th stores
  // (the second's 3 go with it), then the second's 4th since (its 7th), and so on: five
  // stores in twenty frames of the site became two.
  EXPECT_EQ(first_durable, (std::vector<uint64_t>{0, 0, 0, 4, 4, 4, 4, 7, 7, 7}));
  EXPECT_EQ(second_durable, (std::vector<uint64_t>{0, 0, 0, 3, 3, 3, 7, 7, 7, 7}));
}

TEST(SiteRegistry, StoresTheSitesDictionariesAndLearnerAndRestoresThemExactly) {
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry::Options options;
  options.flush_every_frames = 50;
  SiteRegistry registry(**sites, options);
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
  SiteRegistry reopened(**sites, options);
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

// Every write of a store that learns (map tiles, dictionaries, learner, objects, sessions)
// is failed in turn: the frames stay applied in memory, the failure is reported, what is
// durable stands still, and the next store that can write stores everything.
TEST(SiteRegistry, AStoreFailingAtAnyWriteLosesNothingAndDurableNeverRunsAhead) {
  const std::vector<SensorFrame> frames = ExplorationFrames(400);
  SiteRegistry::Options options;
  options.flush_every_frames = 1000;  // only the test's own stores
  // Where the first learning step comes, and how many writes the store after it makes.
  std::size_t learning_frame = 0;
  int64_t writes = 0;
  {
    testing::TempDir data_dir;
    auto sites = storage::SiteDirectory::Open(data_dir.path());
    ASSERT_TRUE(sites.ok()) << sites.status();
    SiteRegistry registry(**sites, options);
    ASSERT_TRUE(registry.CreateSite("sim", "", 0.0).ok());
    for (; learning_frame < frames.size(); ++learning_frame) {
      if (!registry.Ingest(frames[learning_frame])->frame.learned.empty()) break;
    }
    ASSERT_LT(learning_frame, frames.size()) << "nothing was learned";
    (*sites)->write_faults().Arm(0, absl::OkStatus());  // count only
    ASSERT_TRUE(registry.Flush("sim").ok());
    writes = (*sites)->write_faults().writes();
  }
  ASSERT_GT(writes, 5);
  for (int64_t n = 1; n <= writes; ++n) {
    testing::TempDir data_dir;
    auto sites = storage::SiteDirectory::Open(data_dir.path());
    ASSERT_TRUE(sites.ok()) << sites.status();
    SiteRegistry registry(**sites, options);
    ASSERT_TRUE(registry.CreateSite("sim", "", 0.0).ok());
    for (std::size_t i = 0; i <= learning_frame; ++i) ASSERT_TRUE(registry.Ingest(frames[i]).ok());
    (*sites)->write_faults().Arm(n, absl::ResourceExhaustedError("disk full (injected)"));
    EXPECT_EQ(registry.Flush("sim").code(), absl::StatusCode::kResourceExhausted) << "write " << n;
    // No frame of the session is durable yet: it is absent, or at 0.
    const std::map<std::string, DurablePoint> durable = *registry.DurablePoints("sim");
    const auto session = durable.find(frames[0].session_id);
    EXPECT_TRUE(session == durable.end() || session->second.sequence == 0u) << "write " << n;
    EXPECT_FALSE(registry.Flush("sim").ok());  // still failing
    // Both failures are counted, and the third in a row makes the server unhealthy.
    EXPECT_EQ(registry.storage_health().failures, 2u) << "write " << n;
    EXPECT_TRUE(registry.storage_health().healthy) << "write " << n;
    EXPECT_FALSE(registry.Flush("sim").ok());
    EXPECT_EQ(registry.storage_health().failures_in_a_row, 3u);
    EXPECT_FALSE(registry.storage_health().healthy);
    EXPECT_NE(registry.storage_health().last_error.find("disk full (injected)"), std::string::npos);
    (*sites)->write_faults().Disarm();
    ASSERT_TRUE(registry.Flush("sim").ok()) << "write " << n;
    EXPECT_EQ(registry.storage_health().failures_in_a_row, 0u);
    EXPECT_TRUE(registry.storage_health().healthy);
    const std::map<std::string, DurablePoint> stored = *registry.DurablePoints("sim");
    ASSERT_TRUE(stored.contains(frames[0].session_id)) << "write " << n;
    EXPECT_EQ(stored.at(frames[0].session_id).sequence, frames[learning_frame].sequence);
    // Everything is stored: a registry that loads the site sees what the first one holds.
    SiteRegistry reopened(**sites, options);
    ClusterMemory learned;
    std::size_t objects = 0;
    ASSERT_TRUE(registry.ReadSite("sim", [&](const storage::SiteRecord&, const SitePipeline& p) {
      learned = p.learner_memory();
      objects = p.objects().objects().size();
      return absl::OkStatus();
    }).ok());
    ASSERT_TRUE(reopened.ReadSite("sim", [&](const storage::SiteRecord&, const SitePipeline& p) {
      EXPECT_TRUE(p.learner_memory() == learned) << "write " << n;
      EXPECT_EQ(p.objects().objects().size(), objects) << "write " << n;
      EXPECT_EQ(p.sessions().at(frames[0].session_id).last_sequence, frames[learning_frame].sequence);
      return absl::OkStatus();
    }).ok());
  }
}

// A learning step is stored with its frame's batch, never alone (a step is durable exactly
// when the frame that made it is), and a watcher hears of the objects it made once they
// are stored.
TEST(SiteRegistry, ALearningStepIsStoredWithItsBatchAndWatchersHearOfItOnceStored) {
  const std::vector<SensorFrame> frames = ExplorationFrames(400);
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry::Options options;
  options.flush_every_frames = 1000;  // only the test's own store
  SiteRegistry registry(**sites, options);
  ASSERT_TRUE(registry.CreateSite("sim", "", 0.0).ok());
  std::atomic<int> told{0};
  std::shared_ptr<ObjectEventHub::Watcher> watcher = registry.events().Watch("sim", [&] { ++told; });
  std::size_t learning_frame = 0;
  for (; learning_frame < frames.size(); ++learning_frame) {
    absl::StatusOr<IngestResult> result = registry.Ingest(frames[learning_frame]);
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_EQ(result->durable.sequence, 0u) << "frame " << learning_frame << " stored alone";
    const std::vector<LearnedTrack>& learned = result->frame.learned;
    if (std::any_of(learned.begin(), learned.end(), [](const LearnedTrack& l) { return !l.object.events.empty(); })) {
      break;
    }
  }
  ASSERT_LT(learning_frame, frames.size()) << "no learning step made an object";
  v1::ObjectEvent event;
  EXPECT_EQ(told.load(), 0);
  EXPECT_FALSE(watcher->Pop(event)) << "told of an object that is not stored";
  SiteRegistry unstored(**sites, options);
  ASSERT_TRUE(unstored.ReadSite("sim", [&](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_TRUE(p.learner_memory().models().empty()) << "the step was stored without its frame";
    return absl::OkStatus();
  }).ok());

  ASSERT_TRUE(registry.Flush("sim").ok());
  EXPECT_EQ(told.load(), 1);
  ASSERT_TRUE(watcher->Pop(event));
  EXPECT_EQ(event.kind(), v1::ObjectEvent::KIND_NEW);
  ASSERT_TRUE(registry.Flush("sim").ok());
  EXPECT_EQ(told.load(), 1) << "published twice";
  SiteRegistry stored(**sites, options);
  ASSERT_TRUE(stored.ReadSite("sim", [&](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_FALSE(p.learner_memory().models().empty());
    EXPECT_EQ(p.sessions().at(frames[0].session_id).last_sequence, frames[learning_frame].sequence);
    return absl::OkStatus();
  }).ok());
  registry.events().Unwatch("sim", watcher);
}

TEST(SiteRegistry, ASiteThatCannotBeLoadedIsRefusedWithoutReReadingItOnEveryFrameAndOthersGoOn) {
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry::Options options;
  options.load_retry_s = 3600.0;
  {
    SiteRegistry writer(**sites, options);
    ASSERT_TRUE(writer.CreateSite("broken", "", 0.0).ok());
    ASSERT_TRUE(writer.CreateSite("fine", "", 0.0).ok());
  }
  // A learner this build does not know stands for any state that cannot be loaded.
  {
    auto broken = (*sites)->OpenSite("broken");
    ASSERT_TRUE(broken.ok()) << broken.status();
    storage::Database& file = *(*broken)->db;
    ASSERT_TRUE(file.WriteTransaction([&] {
      return file.Execute(
          "INSERT INTO learner_state (site_id, clusterer, next_model_id, next_cluster_id) "
          "VALUES ('broken', 'from-the-future', 1, 1)");
    }).ok());
  }
  SiteRegistry registry(**sites, options);
  const absl::Status refused = registry.Ingest(RoomFrames(1, "broken")[0]).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(refused.message()), ::testing::HasSubstr("'from-the-future'"));
  // Repaired behind the registry's back: the refusal stands until the retry time, so the
  // site was not read again (had it been, it would now load).
  {
    auto broken = (*sites)->OpenSite("broken");
    ASSERT_TRUE(broken.ok()) << broken.status();
    storage::Database& file = *(*broken)->db;
    ASSERT_TRUE(file.WriteTransaction([&] { return file.Execute("DELETE FROM learner_state"); }).ok());
  }
  EXPECT_EQ(registry.Ingest(RoomFrames(1, "broken")[0]).status().code(), absl::StatusCode::kFailedPrecondition);
  // Another site is served meanwhile, and an unknown one leaves no slot behind.
  EXPECT_TRUE(registry.Ingest(RoomFrames(1, "fine")[0]).ok());
  EXPECT_EQ(registry.Ingest(RoomFrames(1, "nowhere")[0]).status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(registry.FlushAll().ok());
  // With no wait, the next frame loads it again, and now it loads.
  SiteRegistry::Options eager = options;
  eager.load_retry_s = 0.0;
  SiteRegistry retrying(**sites, eager);
  EXPECT_TRUE(retrying.Ingest(RoomFrames(1, "broken")[0]).ok());
}

TEST(SiteRegistry, IdleSitesAreStoredAndReleasedAndComeBackWhenUsed) {
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry::Options options;
  options.release_idle_site_s = 0.0;  // any site not in use right now
  options.max_loaded_sites = 1;
  SiteRegistry registry(**sites, options);
  ASSERT_TRUE(registry.CreateSite("lab", "", 0.0).ok());
  ASSERT_TRUE(registry.CreateSite("hall", "", 0.0).ok());
  const std::vector<SensorFrame> lab = RoomFrames(4, "lab");
  for (int i = 0; i < 2; ++i) ASSERT_TRUE(registry.Ingest(lab[i]).ok());
  // One site is all this registry holds: another is refused until the first is released.
  const absl::Status full = registry.Ingest(RoomFrames(1, "hall")[0]).status();
  EXPECT_EQ(full.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(full.message()), ::testing::HasSubstr("at most 1 sites in memory"));
  registry.ReleaseIdleSites();  // stores lab's two frames, then lets it go
  EXPECT_EQ((*registry.DurablePoints("hall")).size(), 0u);  // hall loads now
  registry.ReleaseIdleSites();
  // lab comes back from storage and goes on where it was.
  absl::StatusOr<IngestResult> third = registry.Ingest(lab[2]);
  ASSERT_TRUE(third.ok()) << third.status();
  EXPECT_EQ(third->frame.placement, Placement::kOdometryAsMapFrame);
  EXPECT_EQ(registry.Ingest(lab[1]).status().code(), absl::StatusCode::kAlreadyExists);
  ASSERT_TRUE(registry.ReadSite("lab", [](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_EQ(p.sessions().at("run").frames_accepted, 3u);
    return absl::OkStatus();
  }).ok());
}

// Three sites fed in turn, with a budget for half of their maps: the two used longest
// ago are stored and released, the one used last stays, and a released one comes back
// where it was.
TEST(SiteRegistry, BeyondTheMemoryBudgetTheLeastRecentlyUsedSitesAreReleased) {
  testing::TempDir data_dir;
  auto directory = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(directory.ok()) << directory.status();
  SiteRegistry::Options options;
  const std::vector<std::string> sites = {"lab", "hall", "yard"};
  {
    SiteRegistry feeding(**directory, options);
    for (const std::string& site : sites) {
      ASSERT_TRUE(feeding.CreateSite(site, "", 0.0).ok());
      for (const SensorFrame& frame : RoomFrames(2, site)) ASSERT_TRUE(feeding.Ingest(frame).ok());
    }
    ASSERT_TRUE(feeding.FlushAll().ok());
  }
  auto load_all = [&](SiteRegistry& registry) {
    for (const std::string& site : sites) {
      ASSERT_TRUE(registry.ReadSite(site, [](const auto&, const auto&) { return absl::OkStatus(); }).ok());
    }
  };
  SiteRegistry measuring(**directory, options);
  load_all(measuring);
  const std::size_t all_three = measuring.LoadedMapBytes();  // as loaded (no field computed yet)
  ASSERT_GT(all_three, 0u);

  options.memory_budget_bytes = all_three / 2;
  SiteRegistry registry(**directory, options);
  load_all(registry);
  ASSERT_EQ(registry.LoadedMapBytes(), all_three);
  registry.EnforceMemoryBudget();
  EXPECT_EQ(registry.LoadedMapBytes(), all_three / 3);  // the three rooms' maps are alike
  // yard, used last, stayed: using it loads nothing more...
  ASSERT_TRUE(registry.ReadSite("yard", [](const auto&, const auto&) { return absl::OkStatus(); }).ok());
  EXPECT_EQ(registry.LoadedMapBytes(), all_three / 3);
  // ...while lab had gone, and comes back as stored.
  EXPECT_EQ((*registry.DurablePoints("lab")).at("run").sequence, 2u);
  EXPECT_EQ(registry.LoadedMapBytes(), 2 * (all_three / 3));
}

TEST(SiteRegistry, ASiteForgetsItsLeastRecentlyFedSessionsBeyondTheCount) {
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry::Options options;
  options.sessions.max_count = 2;
  options.pipeline.forget_session_state_s = 0.0;  // perception forgets a session once its tracks end
  {
    SiteRegistry registry(**sites, options);
    ASSERT_TRUE(registry.CreateSite("lab", "", 0.0).ok());
    for (const std::string session : {"first", "second", "third"}) {
      sim::RoomScenario room;
      room.frames = 2;
      for (const SensorFrame& frame : sim::RoomFrames(room, "lab", session)) ASSERT_TRUE(registry.Ingest(frame).ok());
      ASSERT_TRUE(registry.EndSessionTracks("lab", session).ok());
    }
    registry.EndIdleTracks();
    ASSERT_TRUE(registry.FlushAll().ok());
  }
  // The first registry's last store left three and forgot the one fed first.
  SiteRegistry reopened(**sites, options);
  absl::StatusOr<std::map<std::string, DurablePoint>> durable = reopened.DurablePoints("lab");
  ASSERT_TRUE(durable.ok()) << durable.status();
  EXPECT_EQ(durable->size(), 2u);
  EXPECT_FALSE(durable->contains("first"));
  // ...and storage forgot it too: a third registry finds the same two.
  SiteRegistry third(**sites, SiteRegistry::Options{});
  EXPECT_EQ((*third.DurablePoints("lab")).size(), 2u);
}

TEST(SiteRegistry, ADeletedSiteRefusesFurtherFrames) {
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry registry(**sites, SiteRegistry::Options{});
  ASSERT_TRUE(registry.CreateSite("lab", "", 0.0).ok());
  std::vector<SensorFrame> frames = RoomFrames(2);
  ASSERT_TRUE(registry.Ingest(frames[0]).ok());
  ASSERT_TRUE(registry.DeleteSite("lab").ok());
  EXPECT_EQ(registry.Ingest(frames[1]).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(registry.DeleteSite("lab").code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(registry.ListSites()->empty());
  EXPECT_FALSE(std::filesystem::exists((*sites)->SiteFilePath("lab"))) << "its file is removed with it";
  // Created again, it starts afresh: no session, nothing mapped.
  ASSERT_TRUE(registry.CreateSite("lab", "", 0.0).ok());
  ASSERT_TRUE(registry.ReadSite("lab", [](const storage::SiteRecord&, const SitePipeline& p) {
    EXPECT_TRUE(p.sessions().empty());
    EXPECT_EQ(p.grid().ObservedCellCount(), 0u);
    return absl::OkStatus();
  }).ok());
}

// Holds a site's file locked for writing from another connection (a backup tool, a stuck
// disk) until destroyed; held() says whether the lock was taken at all.
class HeldWriteLock {
 public:
  explicit HeldWriteLock(storage::Database& db) {
    holder_ = std::thread([&db, this] {
      bool took = false;
      db.WriteTransaction([&] {
        took = true;
        locked_.set_value(true);
        release_.get_future().wait();
        return absl::OkStatus();
      }).IgnoreError();
      if (!took) locked_.set_value(false);  // BEGIN IMMEDIATE itself failed
    });
    held_ = locked_.get_future().get();
  }
  ~HeldWriteLock() {
    release_.set_value();
    holder_.join();
  }
  bool held() const { return held_; }

 private:
  std::promise<bool> locked_;
  std::promise<void> release_;
  std::thread holder_;
  bool held_ = false;
};

// Sites store through files of their own: while one site's file is held locked, that
// site's stores wait out the busy timeout and fail (the control), and another site's
// frames are stored and acknowledged durable all the while, where one shared file would
// have failed them too.
TEST(SiteRegistry, OneSitesFileHeldLockedDoesNotHoldUpAnotherSitesStores) {
  testing::TempDir data_dir;
  storage::SiteDirectory::Options impatient;
  impatient.database.busy_timeout_ms = 200;
  auto sites = storage::SiteDirectory::Open(data_dir.path(), impatient);
  ASSERT_TRUE(sites.ok()) << sites.status();
  SiteRegistry::Options options;
  options.flush_every_frames = 1;
  SiteRegistry registry(**sites, options);
  ASSERT_TRUE(registry.CreateSite("locked", "", 0.0).ok());
  ASSERT_TRUE(registry.CreateSite("free", "", 0.0).ok());
  const std::vector<SensorFrame> locked_frames = RoomFrames(3, "locked");
  ASSERT_TRUE(registry.Ingest(locked_frames[0]).ok());  // loaded before the lock is taken
  auto held = (*sites)->OpenSite("locked");
  ASSERT_TRUE(held.ok());
  HeldWriteLock lock(*(*held)->db);
  ASSERT_TRUE(lock.held());
  absl::StatusOr<IngestResult> blocked = registry.Ingest(locked_frames[1]);
  ASSERT_TRUE(blocked.ok()) << blocked.status();
  EXPECT_FALSE(blocked->storage.ok()) << "the lock held nothing up: the test shows nothing";
  for (const SensorFrame& frame : RoomFrames(3, "free")) {
    absl::StatusOr<IngestResult> result = registry.Ingest(frame);
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_TRUE(result->storage.ok()) << result->storage;
    EXPECT_EQ(result->durable.sequence, frame.sequence);
  }
}


// What one frame made, to compare two runs frame by frame.
struct FrameSign {
  std::size_t detections = 0, started = 0, ended = 0, learned = 0;
  bool operator==(const FrameSign&) const = default;
};
using FrameKey = std::pair<std::string, uint64_t>;  // session, sequence

std::vector<SensorFrame> DaysFrames(int runs) {
  sim::ScenarioOptions scenario;
  scenario.kind = sim::ScenarioKind::kDays;
  scenario.runs = runs;
  scenario.seed = 3;
  scenario.laser_rate_hz = 8.0;
  auto runner = *sim::ScenarioRunner::Create(scenario);
  std::vector<SensorFrame> frames;
  for (std::optional<sim::SimFrame> f = runner->Next(); f; f = runner->Next()) {
    f->frame.site_id = "sim";
    frames.push_back(std::move(f->frame));
  }
  return frames;
}

// Feeds frames[from, to) as a robot would (a session's tracks ended when the next begins),
// recording what each frame that is not replayed made.
void Feed(SiteRegistry& registry, const std::vector<SensorFrame>& frames, std::size_t from, std::size_t to,
          std::map<FrameKey, FrameSign>& signs) {
  for (std::size_t i = from; i < to; ++i) {
    if (i > from && frames[i].session_id != frames[i - 1].session_id) {
      ASSERT_TRUE(registry.EndSessionTracks("sim", frames[i - 1].session_id).ok());
    }
    absl::StatusOr<IngestResult> r = registry.Ingest(frames[i]);
    ASSERT_TRUE(r.ok()) << r.status();
    if (r->frame.replayed) continue;
    signs[{frames[i].session_id, frames[i].sequence}] = {r->frame.detections.size(), r->frame.tracks_started.size(),
                                                         r->frame.tracks_ended.size(), r->frame.learned.size()};
  }
}

std::size_t ObjectCount(SiteRegistry& registry) {
  std::size_t objects = 0;
  EXPECT_TRUE(registry.ReadSite("sim", [&](const storage::SiteRecord&, const SitePipeline& p) {
    objects = p.objects().objects().size();
    return absl::OkStatus();
  }).ok());
  return objects;
}

// A server that stops with tracks open and loads the site again, fed from the replay point
// it stored, perceives every later frame as the one that never stopped: the same
// detections, tracks and learning steps. Before, the tracks open were lost, the cells'
// return counts were not stored (free cells that are structure took for new ground), and
// the loaded tiles' order changed where the localiser drew its hypotheses.
TEST(SiteRegistry, ASiteStoppedWithTracksOpenAndLoadedAgainPerceivesAsIfItHadNotStopped) {
  const std::vector<SensorFrame> frames = DaysFrames(2);
  constexpr std::size_t kStop = 600;  // in the first day, with a track open
  std::map<FrameKey, FrameSign> whole, resumed;
  std::size_t whole_objects = 0, resumed_objects = 0;
  {
    testing::TempDir data_dir;
    auto sites = storage::SiteDirectory::Open(data_dir.path());
    SiteRegistry registry(**sites, SiteRegistry::Options{});
    ASSERT_TRUE(registry.CreateSite("sim", "", 0.0).ok());
    Feed(registry, frames, 0, frames.size(), whole);
    whole_objects = ObjectCount(registry);
  }
  testing::TempDir data_dir;
  auto sites = storage::SiteDirectory::Open(data_dir.path());
  uint64_t replay_from = 0;
  {
    SiteRegistry stopped(**sites, SiteRegistry::Options{});
    ASSERT_TRUE(stopped.CreateSite("sim", "", 0.0).ok());
    Feed(stopped, frames, 0, kStop, resumed);
    ASSERT_TRUE(stopped.FlushAll().ok());
    replay_from = (*stopped.DurablePoints("sim")).at(frames[kStop - 1].session_id).replay_from;
  }
  ASSERT_LT(replay_from, frames[kStop - 1].sequence) << "a track was open where it stopped";
  SiteRegistry loaded(**sites, SiteRegistry::Options{});
  const std::size_t resume_at = kStop - (frames[kStop - 1].sequence - replay_from + 1);
  Feed(loaded, frames, resume_at, frames.size(), resumed);
  resumed_objects = ObjectCount(loaded);
  std::size_t differing = 0, learned_whole = 0, learned_resumed = 0;
  for (const auto& [key, sign] : whole) {
    differing += resumed[key] != sign;
    learned_whole += sign.learned;
    learned_resumed += resumed[key].learned;
  }
  EXPECT_EQ(differing, 0u) << "of " << whole.size() << " frames";
  EXPECT_EQ(learned_resumed, learned_whole);
  EXPECT_EQ(resumed_objects, whole_objects);
}

}  // namespace
}  // namespace semap::server
