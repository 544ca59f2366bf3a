// Crash safety: the server is killed (SIGKILL) at random moments while a robot streams and
// the learner learns, many times over with a fixed seed, and restarted on the same file.
// After every kill the file must be a sound database, hold every frame and learning step
// the server had acknowledged as durable, and load into a learner and an object memory
// whose invariants hold; and learning must go on after the restarts.

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <random>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/objects_client.h"
#include "robot-agent/frame_to_proto.h"
#include "robot-agent/sim/scenario.h"
#include "server/site_registry.h"
#include "storage/database.h"
#include "tests/e2e/e2e_support.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

constexpr uint32_t kSeed = 20261216;  // the kill times; change it to try other moments
constexpr int kKills = 8;
constexpr int kFrames = 1600;

// What the server acknowledged: the highest durable_sequence, and the learning steps that
// kept a model in frames up to it.
struct Acknowledged {
  uint64_t durable = 0;
  std::vector<std::pair<uint64_t, bool>> learned;  // (frame sequence, kept)
  // Each final recognition that ended in an object, which books a sighting of the track.
  // Track ids start again with each server, so a sighting is known by the server's run.
  struct Sighted {
    uint64_t sequence = 0;
    int run = 0;
    uint64_t track = 0;
  };
  std::vector<Sighted> sighted;
  uint64_t current_frame = 0;
  uint64_t KeptUpToDurable() const {
    uint64_t n = 0;
    for (const auto& [sequence, kept] : learned) n += kept && sequence <= durable;
    return n;
  }
  // Per track id, how many sightings the acknowledged durable frames booked (a track id
  // may come again after a restart: its tracker starts afresh).
  std::map<std::pair<int, uint64_t>, int> SightingsUpToDurable() const {
    std::map<std::pair<int, uint64_t>, int> count;
    for (const Sighted& s : sighted) count[{s.run, s.track}] += s.sequence <= durable;
    return count;
  }
};

// The wall-clock time (Unix seconds) each server run began: a stored sighting's seen_at
// (the server's clock) says which run booked it.
using RunStarts = std::vector<double>;

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Per (server run, track id), the sightings of site "sim" that are stored.
std::map<std::pair<int, uint64_t>, int> StoredSightings(storage::Database& db, const RunStarts& runs) {
  std::map<std::pair<int, uint64_t>, int> count;
  const absl::Status read = db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<storage::Statement> rows =
        db.Prepare("SELECT track_id, seen_at FROM sightings WHERE site_id = 'sim'");
    if (!rows.ok()) return rows.status();
    for (absl::StatusOr<bool> row = rows->Step(); row.ok() && *row; row = rows->Step()) {
      const double seen_at = rows->ColumnDouble(1);
      const int run = static_cast<int>(std::upper_bound(runs.begin(), runs.end(), seen_at) - runs.begin()) - 1;
      ++count[{run, static_cast<uint64_t>(rows->ColumnInt(0))}];
    }
    return absl::OkStatus();
  });
  EXPECT_TRUE(read.ok()) << read;
  return count;
}

std::vector<v1::SensorFrame> ExplorationFrames() {
  sim::ScenarioOptions scenario;
  scenario.kind = sim::ScenarioKind::kExploration;
  scenario.laser_rate_hz = 8.0;
  auto runner = *sim::ScenarioRunner::Create(scenario);
  std::vector<v1::SensorFrame> frames;
  while (frames.size() < kFrames) {
    std::optional<sim::SimFrame> f = runner->Next();
    if (!f) break;
    f->frame.site_id = "sim";
    frames.push_back(agent::ToProto(f->frame));
  }
  return frames;
}

// The learner's and the object memory's invariants, as loaded from the file.
void ExpectInvariants(const SitePipeline& pipeline) {
  const ClusterMemory& memory = pipeline.learner_memory();
  std::set<ModelId> clustered;
  for (const auto& [id, cluster] : memory.clusters()) {
    EXPECT_LT(id, memory.next_cluster_id());
    for (ModelId m : cluster.members) {
      EXPECT_TRUE(memory.HasModel(m)) << "cluster " << id << " holds a model that is not there";
      EXPECT_TRUE(clustered.insert(m).second) << "model " << m << " is in two clusters";
    }
  }
  for (const auto& [id, model] : memory.models()) {
    EXPECT_LT(id, memory.next_model_id());
    for (const auto& [other, weight] : memory.Edges(id)) {
      EXPECT_TRUE(memory.HasModel(other)) << "an edge of model " << id << " leads nowhere";
      EXPECT_DOUBLE_EQ(memory.Edges(other).at(id), weight) << "edges must be symmetric";
    }
  }
  std::set<ModelId> owned;
  for (const auto& [id, object] : pipeline.objects().objects()) {
    EXPECT_LT(id, pipeline.objects().next_id());
    for (ModelId m : object.models) {
      EXPECT_TRUE(memory.HasModel(m)) << "object " << id << " owns a model the learner does not hold";
      EXPECT_TRUE(owned.insert(m).second) << "model " << m << " belongs to two objects";
    }
  }
}

// Opens the file as a restarted server would, and checks it against what was acknowledged.
void ExpectSoundAndComplete(const std::string& path, const Acknowledged& acked, const RunStarts& runs,
                            uint64_t* stored_sequence,
                            uint64_t* next_model_id) {
  absl::StatusOr<std::unique_ptr<storage::SiteDirectory>> sites = storage::SiteDirectory::Open(path);
  ASSERT_TRUE(sites.ok()) << sites.status();
  absl::StatusOr<std::unique_ptr<storage::SiteFile>> file = (*sites)->OpenSite("sim");
  ASSERT_TRUE(file.ok()) << file.status();
  storage::Database& db = *(*file)->db;
  std::string integrity;
  ASSERT_TRUE(db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<storage::Statement> check = db.Prepare("PRAGMA integrity_check");
    if (!check.ok()) return check.status();
    if (absl::StatusOr<bool> row = check->Step(); !row.ok()) return row.status();
    integrity = check->ColumnText(0);
    return absl::OkStatus();
  }).ok());
  EXPECT_EQ(integrity, "ok");
  server::SiteRegistry registry(**sites, server::SiteRegistry::Options{});
  ASSERT_TRUE(registry.ReadSite("sim", [&](const storage::SiteRecord&, const SitePipeline& p) {
    const uint64_t sequence = p.sessions().empty() ? 0 : p.sessions().begin()->second.last_sequence;
    EXPECT_GE(sequence, acked.durable) << "an acknowledged frame was lost";
    // Every acknowledged learning step that ended in an object booked a sighting with it,
    // in the same transaction: each of them is stored.
    const std::map<std::pair<int, uint64_t>, int> stored = StoredSightings(db, runs);
    for (const auto& [run_and_track, acknowledged] : acked.SightingsUpToDurable()) {
      const auto it = stored.find(run_and_track);
      EXPECT_GE(it == stored.end() ? 0 : it->second, acknowledged)
          << "an acknowledged learning step of track " << run_and_track.second << " (server run "
          << run_and_track.first << ") was lost";
    }
    ExpectInvariants(p);
    *stored_sequence = sequence;
    *next_model_id = p.learner_memory().next_model_id();
    return absl::OkStatus();
  }).ok());
}

TEST(CrashSafety, KilledAtRandomMomentsTheServerLosesNothingItAcknowledgedAndLearnsOn) {
  TempDir dir;
  const std::string db = dir.File("data");
  const std::vector<v1::SensorFrame> frames = ExplorationFrames();
  RunStarts runs{UnixSeconds()};
  auto server = ServerProcess::Start(db);
  ASSERT_TRUE(server.ok()) << server.status();
  const std::string address = (*server)->address();
  ASSERT_TRUE(client::SemapClient(address).CreateMap("sim", "", 0.0).ok());
  std::mt19937 rng(kSeed);
  std::uniform_int_distribution<int> delay_ms(150, 700);
  Acknowledged acked;
  uint64_t resume_after = 0, models_made_by_first_kill = 0;
  for (int kill = 0; kill <= kKills; ++kill) {
    std::size_t next = resume_after;  // sequence n is frames[n - 1]
    client::SemapClient client(address);
    auto on_event = [&](const v1::PerceptionEvent& e) {
      if (e.has_frame_accepted()) {
        acked.current_frame = e.frame_accepted().sequence();
        acked.durable = std::max(acked.durable, e.frame_accepted().durable_sequence());
      }
      if (e.has_recognition() && !e.recognition().provisional()) {
        acked.learned.emplace_back(acked.current_frame, e.recognition().kept());
        if (e.recognition().object_id() != 0) {
          acked.sighted.push_back({acked.current_frame, kill, e.recognition().track_id()});
        }
      }
    };
    std::thread killer;
    if (kill < kKills) {
      killer = std::thread([&, wait = delay_ms(rng)] {
        std::this_thread::sleep_for(std::chrono::milliseconds(wait));
        (*server)->Stop(SIGKILL);
      });
    }
    client::StreamFrames(*client.channel(), [&]() -> std::optional<v1::SensorFrame> {
      if (next >= frames.size()) return std::nullopt;
      return frames[next++];
    }, on_event);
    if (kill == kKills) {
      (*server)->Stop(SIGTERM);
    } else {
      killer.join();
    }
    uint64_t next_model_id = 0;
    ExpectSoundAndComplete(db, acked, runs, &resume_after, &next_model_id);
    // What the killed server told of frames it had not stored died with it: those frames
    // are sent again, and what the next server makes of them is acknowledged anew.
    std::erase_if(acked.learned, [&](const auto& step) { return step.first > resume_after; });
    std::erase_if(acked.sighted, [&](const Acknowledged::Sighted& step) { return step.sequence > resume_after; });
    if (kill == 0) models_made_by_first_kill = next_model_id;
    std::cout << "crash " << kill << ": acknowledged durable " << acked.durable << ", stored " << resume_after
              << ", acknowledged learning steps that kept a model " << acked.KeptUpToDurable() << ", with a sighting "
              << acked.sighted.size() << ", next model id " << next_model_id << "\n";
    if (kill == kKills) {
      EXPECT_EQ(resume_after, frames.size()) << "the last stream ran to its end";
      EXPECT_GT(next_model_id, models_made_by_first_kill) << "learning did not go on after the restarts";
      break;
    }
    runs.push_back(UnixSeconds());
    server = ServerProcess::Start(db, {"--listen", address});
    ASSERT_TRUE(server.ok()) << server.status();
  }
}


// The object memory a run of the days scenario leaves: how many objects and sightings.
struct Memory {
  std::size_t objects = 0;
  uint64_t sightings = 0;
  int reconnects = 0;  // of the robot
};

Memory MemoryOf(const std::string& address) {
  client::SemapClient client(address);
  client::ObjectsClient objects(client.channel(), address);
  v1::ListObjectsRequest request;
  request.set_site_id("sim");
  absl::StatusOr<std::vector<v1::ObjectSummary>> listed = objects.ListObjects(request);
  EXPECT_TRUE(listed.ok()) << listed.status();
  Memory memory;
  if (!listed.ok()) return memory;
  memory.objects = listed->size();
  for (const v1::ObjectSummary& o : *listed) memory.sightings += o.sighting_count();
  return memory;
}

// The frames the server at `address` has accepted over all sessions of site "sim" (0
// while it does not answer).
uint64_t FramesAccepted(const std::string& address) {
  absl::StatusOr<v1::MapInfo> info = client::SemapClient(address).GetMap("sim");
  uint64_t accepted = 0;
  if (info.ok()) {
    for (const v1::SessionInfo& s : info->sessions()) accepted += s.frames_accepted();
  }
  return accepted;
}

// Two days of the house streamed by semap-agent (which keeps its frames and resumes after
// a restart) to a server SIGKILLed `kills` times and restarted on the same directory. Each
// kill comes a seeded number of frames after the robot streams again, so that every kill
// cuts a stream, whatever the machine's speed.
Memory MemoryAfterTwoDays(int kills, uint32_t kill_seed) {
  TempDir dir;
  const std::string data = dir.File("data");
  auto server = ServerProcess::Start(data);
  EXPECT_TRUE(server.ok()) << server.status();
  if (!server.ok()) return {};
  const std::string address = (*server)->address();
  BackgroundProgram agent(SEMAP_AGENT_BINARY, {"sim", "--scenario", "days", "--runs", "2", "--seed", "3",
                                               "--laser-rate", "8", "--rate", "max", "--server", address});
  std::mt19937 rng(kill_seed);
  std::uniform_int_distribution<uint64_t> frames_before_kill(150, 600);
  for (int kill = 0; kill < kills; ++kill) {
    const uint64_t at = FramesAccepted(address) + frames_before_kill(rng);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (FramesAccepted(address) < at && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    (*server)->Stop(SIGKILL);
    server = ServerProcess::Start(data, {"--listen", address});
    EXPECT_TRUE(server.ok()) << server.status();
    if (!server.ok()) return {};
  }
  auto [code, output] = agent.Wait();
  EXPECT_EQ(code, 0) << output;
  Memory memory = MemoryOf(address);
  if (const std::size_t at = output.find(" reconnect(s)"); at != std::string::npos) {
    memory.reconnects = std::stoi(output.substr(output.rfind(' ', at - 1) + 1));
  }
  return memory;
}

// Issue 28, item 5: tracks open at a kill were cut and lost, and a restarted site forgot
// which free cells were structure and drew its localiser's hypotheses in another order;
// before this, five kills over two days left 26-31 objects and 45-51 sightings against 33
// and 58 (kill seeds 1-5). The robot now resends from the oldest open track's first frame
// and the server replays the stored ones.
TEST(CrashSafety, KilledMidStreamTheServerResumesToTheMemoryItWouldHaveHad) {
  const Memory whole = MemoryAfterTwoDays(0, 0);
  std::cout << "uninterrupted: " << whole.objects << " objects, " << whole.sightings << " sightings\n";
  ASSERT_GT(whole.objects, 10u);
  for (uint32_t seed : {1u, 2u}) {
    const Memory killed = MemoryAfterTwoDays(5, seed);
    std::cout << "killed 5 times (kill seed " << seed << "): " << killed.reconnects << " reconnects, "
              << killed.objects << " objects, " << killed.sightings << " sightings\n";
    EXPECT_EQ(killed.reconnects, 5) << "every kill cuts a stream";
    EXPECT_NEAR(static_cast<double>(killed.objects), static_cast<double>(whole.objects), 2.0);
    EXPECT_NEAR(static_cast<double>(killed.sightings), static_cast<double>(whole.sightings), 3.0);
  }
}

}  // namespace
}  // namespace semap::testing
