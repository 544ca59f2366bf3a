// semap-agent against a real server: simulated runs, real logs, and a server restart in
// the middle of a stream.

#include <signal.h>

#include <chrono>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/semap_client.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

using ::testing::HasSubstr;

uint64_t Accepted(client::SemapClient& client, const std::string& site) {
  absl::StatusOr<v1::MapInfo> info = client.GetMap(site);
  EXPECT_TRUE(info.ok()) << info.status();
  uint64_t accepted = 0;
  if (info.ok()) {
    for (const auto& s : info->sessions()) accepted += s.frames_accepted();
  }
  return accepted;
}

TEST(Agent, StreamsAShortHouseRunWithEveryFrameAccepted) {
  TempDir dir;
  auto server = ServerProcess::Start(dir.File("semap.db"));
  ASSERT_TRUE(server.ok()) << server.status();
  auto [code, output] = RunProgram(SEMAP_AGENT_BINARY, {"sim", "--world", "house", "--scenario", "days", "--seed", "7",
                                                        "--frames", "400", "--rate", "max", "--server",
                                                        (*server)->address()});
  EXPECT_EQ(code, 0) << output;
  EXPECT_THAT(output, HasSubstr("400 frames sent, 400 accepted, 0 rejected, "));
  client::SemapClient client((*server)->address());
  EXPECT_EQ(Accepted(client, "sim"), 400u);
  EXPECT_GT(client.GetMap("sim")->known_cells(), 10000u);
}

TEST(Agent, ReplaysARealLog) {
  TempDir dir;
  auto server = ServerProcess::Start(dir.File("semap.db"));
  ASSERT_TRUE(server.ok());
  auto [code, output] = RunProgram(SEMAP_AGENT_BINARY, {"replay", std::string(SEMAP_DATA_DIR) + "/intel-corrected.log.gz",
                                                        "--site", "intel", "--rate", "max", "--server",
                                                        (*server)->address()});
  EXPECT_EQ(code, 0) << output;
  client::SemapClient client((*server)->address());
  EXPECT_EQ(Accepted(client, "intel"), 910u);
  // The Intel lab is about 26 x 26 m (SOURCES.md).
  absl::StatusOr<v1::MapInfo> info = client.GetMap("intel");
  ASSERT_TRUE(info.ok()) << info.status();
  EXPECT_NEAR(info->width() * info->resolution(), 40, 15);
}

TEST(Agent, ResumesAfterTheServerCrashesAndComesBack) {
  TempDir dir;
  const std::string db = dir.File("semap.db");
  auto server = ServerProcess::Start(db);
  ASSERT_TRUE(server.ok());
  const std::string address = (*server)->address();
  BackgroundProgram agent(SEMAP_AGENT_BINARY, {"sim", "--world", "house", "--seed", "3", "--frames", "600", "--rate",
                                               "150", "--server", address});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  (*server)->Stop(SIGKILL);  // a crash: whatever was not yet stored is lost
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  auto restarted = ServerProcess::Start(db, {"--listen", address});
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  auto [code, output] = agent.Wait();
  EXPECT_EQ(code, 0) << output;
  EXPECT_THAT(output, HasSubstr("1 reconnect(s)"));
  client::SemapClient client(address);
  absl::StatusOr<v1::MapInfo> info = client.GetMap("sim");
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(info->sessions_size(), 1);
  EXPECT_EQ(info->sessions(0).last_sequence(), 600u);
  EXPECT_EQ(info->sessions(0).frames_rejected(), 0u);
}

TEST(Agent, ExplainsBadUsage) {
  auto [code, output] = RunProgram(SEMAP_AGENT_BINARY, {"sim", "--scenario", "weekend"});
  EXPECT_EQ(code, 2);
  EXPECT_THAT(output, HasSubstr("unknown scenario 'weekend'"));
  auto [missing, why] = RunProgram(SEMAP_AGENT_BINARY, {"replay", "/nonexistent.log"});
  EXPECT_EQ(missing, 2);
  EXPECT_THAT(why, HasSubstr("cannot open log /nonexistent.log"));
}

}  // namespace
}  // namespace semap::testing
