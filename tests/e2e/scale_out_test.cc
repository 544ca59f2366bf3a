// Several semap-servers behind Debian's nginx, configured by deploy/nginx/semap.conf (issue
// 28, item 4): TLS at nginx, and every call routed by the site it is about (the
// x-semap-site header the client library sets) to the one server that owns the site.

#include <signal.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "client/objects_client.h"
#include "client/site_routing.h"
#include "tests/e2e/e2e_support.h"
#include "tests/support/certificates.h"
#include "tests/support/nginx_process.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

// The deployed configuration with this test's addresses and certificate in it.
std::string RouterConfig(int port, const TempDir& certificates, const std::vector<std::string>& servers) {
  std::string config = ReadFileBytes(std::string(SEMAP_PROTO_DIR) + "/../deploy/nginx/semap.conf");
  const std::size_t begin = config.find("    # servers:begin"), end = config.find("    # servers:end");
  if (begin == std::string::npos || end == std::string::npos) {
    ADD_FAILURE() << "deploy/nginx/semap.conf has lost its servers:begin and servers:end lines";
    return config;
  }
  std::string lines;
  for (const std::string& server : servers) absl::StrAppend(&lines, "    server ", server, " max_fails=0;\n");
  config.replace(begin, end - begin, lines);
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = config.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    config.replace(at, from.size(), to);
  };
  replace("listen 443 ssl http2;", absl::StrCat("listen 127.0.0.1:", port, " ssl http2;"));
  replace("/etc/semap/tls/server.pem", certificates.File("server.pem"));
  replace("/etc/semap/tls/server.key", certificates.File("server.key"));
  return config;
}

std::set<std::string> SitesOn(const std::string& address) {
  std::set<std::string> sites;
  absl::StatusOr<v1::ListMapsResponse> listed = client::SemapClient(address).ListMaps();
  EXPECT_TRUE(listed.ok()) << listed.status();
  if (listed.ok()) {
    for (const v1::MapInfo& map : listed->maps()) sites.insert(map.site_id());
  }
  return sites;
}

// A robot sending its frames one every `period`, as a real one does, not as fast as it can.
client::StreamSummary StreamPaced(client::SemapClient& client, const std::vector<v1::SensorFrame>& frames,
                                  std::chrono::milliseconds period) {
  std::size_t next = 0;
  return client::StreamFrames(*client.channel(), [&]() -> std::optional<v1::SensorFrame> {
    if (next >= frames.size()) return std::nullopt;
    if (next > 0) std::this_thread::sleep_for(period);
    return frames[next++];
  });
}

// A client of nginx on `port`, over TLS with the test's CA, with `token` if not empty.
client::SemapClient Through(int port, const TempDir& certificates, const std::string& token) {
  return client::SemapClient(absl::StrCat("127.0.0.1:", port), {ReadFileBytes(certificates.File("ca.pem")), token});
}

TEST(ScaleOut, NginxRoutesEachSiteToOneServerAndOneServerRestartsWhileTheOthersRobotsStream) {
  TempDir dir;
  MakeCertificates(dir);
  auto first = ServerProcess::Start(dir.File("first"));
  auto second = ServerProcess::Start(dir.File("second"));
  ASSERT_TRUE(first.ok() && second.ok());
  const std::string second_address = (*second)->address();
  const int port = FreeLoopbackPort();
  auto nginx = NginxProcess::Start(dir.File("nginx"),
                                   RouterConfig(port, dir, {(*first)->address(), second_address}), port);
  ASSERT_TRUE(nginx.ok()) << nginx.status();
  client::SemapClient router = Through(port, dir, "");

  // Robots of 24 sites, each site created and fed through the router. The ring nginx hashes
  // sites onto is built from the servers' addresses, whose ports are drawn afresh each run:
  // with eight sites, all of them now and then landed on one server (a CI run saw it; by
  // our estimate one run in fifty), with 24 a few in a million.
  std::vector<std::string> sites;
  for (const char* place : {"lab", "hall", "yard", "shop", "depot", "clinic", "office", "annex"}) {
    for (const char* wing : {"north", "south", "west"}) sites.push_back(absl::StrCat(place, "-", wing));
  }
  for (const std::string& site : sites) {
    absl::StatusOr<v1::MapInfo> created = router.CreateMap(site, "", 0.0);
    ASSERT_TRUE(created.ok()) << site << ": " << created.status() << (*nginx)->ErrorLog();
    EXPECT_EQ(StreamAll(router, RoomWireFrames(4, site)).summary.frames_accepted, 4u) << site;
  }
  // Each lives on exactly one server, and both servers hold some.
  const std::set<std::string> on_first = SitesOn((*first)->address()), on_second = SitesOn(second_address);
  std::set<std::string> both;
  for (const std::string& site : on_first) {
    if (on_second.count(site)) both.insert(site);
  }
  EXPECT_TRUE(both.empty()) << "sites on both servers: " << both.size();
  EXPECT_EQ(on_first.size() + on_second.size(), sites.size());
  ASSERT_FALSE(on_first.empty());
  ASSERT_FALSE(on_second.empty());
  // Queries through the router reach the site's server.
  client::ObjectsClient objects(router.channel(), "router");
  for (const std::string& site : sites) {
    absl::StatusOr<v1::MapInfo> map = router.GetMap(site);
    ASSERT_TRUE(map.ok()) << site << ": " << map.status();
    EXPECT_EQ(map->sessions_size(), 1) << site;
    v1::ListObjectsRequest request;
    request.set_site_id(site);
    EXPECT_TRUE(objects.ListObjects(request).ok()) << site;
  }

  // The second server restarts while a robot of the first's streams on through the router.
  const std::string streaming = *on_first.begin(), restarting = *on_second.begin();
  client::StreamSummary robot;
  std::atomic<bool> robot_done{false};
  const std::vector<v1::SensorFrame> tour = RoomWireFrames(150, streaming, "long-tour");
  {
    std::jthread robot_thread([&] {
      robot = StreamPaced(router, tour, std::chrono::milliseconds(20));
      robot_done = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ((*second)->Stop(SIGTERM), 0);
    const absl::Status away = router.GetMap(restarting).status();
    EXPECT_EQ(away.code(), absl::StatusCode::kUnavailable) << away;
    EXPECT_THAT(std::string(away.message()), ::testing::HasSubstr("cannot be reached"));
    auto restarted = ServerProcess::Start(dir.File("second"), {"--listen", second_address});
    EXPECT_TRUE(restarted.ok()) << restarted.status();
    second = std::move(restarted);
    EXPECT_FALSE(robot_done) << "the robot ended before the restart was over: it streamed through none of it";
  }  // the robot's stream ends
  EXPECT_TRUE(robot.status.ok()) << robot.status;
  EXPECT_EQ(robot.frames_accepted, tour.size()) << "the first server's robot was held up by the second's restart";
  absl::StatusOr<v1::MapInfo> back = router.GetMap(restarting);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->sessions_size(), 1) << "the restarted server's site came back as it was stored";

  // A frame of another site than its stream was routed for reaches the routed site's
  // server, which does not hold it, and says why.
  grpc::ClientContext context;
  client::RouteToSite(context, streaming);
  auto stream = v1::Ingest::NewStub(client::SemapClient((*first)->address()).channel())->StreamFrames(&context);
  ASSERT_TRUE(stream->Write(RoomWireFrames(1, restarting, "stray")[0]));
  v1::PerceptionEvent answer;
  ASSERT_TRUE(stream->Read(&answer));
  ASSERT_TRUE(answer.has_frame_rejected());
  EXPECT_EQ(answer.frame_rejected().code(), static_cast<int>(absl::StatusCode::kNotFound));
  EXPECT_THAT(answer.frame_rejected().reason(), ::testing::HasSubstr("the stream was routed for site '" + streaming));
  // And a site is never made on a server the router would not send its calls to.
  grpc::ClientContext create_context;
  client::RouteToSite(create_context, streaming);
  v1::CreateMapRequest create;
  create.set_site_id("elsewhere");
  v1::MapInfo made;
  const grpc::Status misrouted =
      v1::Maps::NewStub(client::SemapClient((*first)->address()).channel())->CreateMap(&create_context, create, &made);
  EXPECT_EQ(misrouted.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(misrouted.error_message(), ::testing::HasSubstr("routed for site"));
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

// The bearer token rides through nginx to the server, which checks its role there.
TEST(ScaleOut, TokensPassThroughNginxAndEachRoleHoldsBehindIt) {
  TempDir dir;
  MakeCertificates(dir);
  WriteFileBytes(dir.File("tokens"), "agent agent-0123456789abcdef\nadmin admin-0123456789abcdef\n");
  auto server = ServerProcess::Start(dir.File("data"), {"--tokens", dir.File("tokens")});
  ASSERT_TRUE(server.ok()) << server.status();
  const int port = FreeLoopbackPort();
  auto nginx = NginxProcess::Start(dir.File("nginx"), RouterConfig(port, dir, {(*server)->address()}), port);
  ASSERT_TRUE(nginx.ok()) << nginx.status();
  client::SemapClient admin = Through(port, dir, "admin-0123456789abcdef");
  client::SemapClient agent = Through(port, dir, "agent-0123456789abcdef");
  EXPECT_EQ(Through(port, dir, "").ListMaps().status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(agent.CreateMap("lab", "", 0.0).status().code(), absl::StatusCode::kPermissionDenied);
  ASSERT_TRUE(admin.CreateMap("lab", "", 0.0).ok());
  EXPECT_EQ(StreamAll(agent, RoomWireFrames(3, "lab")).summary.frames_accepted, 3u);
  client::SemapClient stranger = Through(port, dir, "");
  EXPECT_EQ(StreamAll(stranger, RoomWireFrames(1, "lab", "stranger")).summary.status.code(),
            absl::StatusCode::kUnauthenticated);
}

}  // namespace
}  // namespace semap::testing
