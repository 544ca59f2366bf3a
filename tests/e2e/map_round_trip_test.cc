// A real semap-server on a free loopback port: a room is streamed in, its map comes out,
// and survives a restart byte for byte.

#include <signal.h>

#include <filesystem>
#include <thread>

#include <cmath>

#include <gmock/gmock.h>
#include <grpcpp/client_context.h>
#include <gtest/gtest.h>

#include "semap/v1/objects.grpc.pb.h"
#include "tests/e2e/e2e_support.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

using ::testing::HasSubstr;

// Checks the raw map against the known room: walls occupied, inside free.
void ExpectRoom(const v1::StaticMap& map) {
  ASSERT_EQ(map.data().size(), static_cast<std::size_t>(map.width()) * map.height());
  EXPECT_NEAR(map.width() * map.resolution(), 6.0, 0.16);
  EXPECT_NEAR(map.height() * map.resolution(), 4.0, 0.16);
  auto cell = [&](double x, double y) {
    const int cx = static_cast<int>(std::floor((x - map.origin().x()) / map.resolution()));
    const int cy = static_cast<int>(std::floor((y - map.origin().y()) / map.resolution()));
    return static_cast<int8_t>(map.data()[static_cast<std::size_t>(cy) * map.width() + cx]);
  };
  int wall = 0, wall_occupied = 0, inside = 0, inside_free = 0;
  for (double s = 0.2; s < 5.8; s += 0.05) {
    for (double y : {0.0, 4.0}) {
      ++wall;
      wall_occupied += std::max(cell(s, y - 0.025), cell(s, y + 0.025)) > 65;
    }
  }
  for (double x = 0.3; x < 5.7; x += 0.05) {
    for (double y = 0.3; y < 3.7; y += 0.05) {
      ++inside;
      const int8_t v = cell(x, y);
      inside_free += v >= 0 && v < 35;
    }
  }
  EXPECT_GE(wall_occupied, 0.95 * wall) << wall_occupied << " / " << wall;
  EXPECT_GE(inside_free, 0.99 * inside) << inside_free << " / " << inside;
}

TEST(MapRoundTrip, StreamedRoomComesOutAsAMapThatSurvivesARestart) {
  TempDir dir;
  const std::string db = dir.File("data");
  auto server = ServerProcess::Start(db);
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  EXPECT_EQ(*client.Health(), "SERVING");
  ASSERT_TRUE(client.CreateMap("room", "6 x 4 m room", 0.0).ok());

  const std::vector<v1::SensorFrame> frames = RoomWireFrames(8, "room");
  const Exchange exchange = StreamAll(client, frames);
  ASSERT_TRUE(exchange.summary.status.ok()) << exchange.summary.status;
  EXPECT_EQ(exchange.summary.frames_accepted, 8u);
  EXPECT_EQ(exchange.summary.frames_rejected, 0u);
  ASSERT_EQ(exchange.answers.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    const v1::FrameAccepted& accepted = exchange.answers[i].frame_accepted();
    EXPECT_EQ(accepted.sequence(), i + 1);
    EXPECT_EQ(accepted.source(), v1::LOCALISATION_SOURCE_ODOMETRY_AS_MAP_FRAME);
    EXPECT_DOUBLE_EQ(accepted.map_pose().x(), frames[i].odometry().x());
  }

  absl::StatusOr<v1::StaticMap> raw = client.GetStaticMap("room", v1::MAP_FORMAT_RAW);
  ASSERT_TRUE(raw.ok()) << raw.status();
  ExpectRoom(*raw);
  absl::StatusOr<v1::StaticMap> pgm = client.GetStaticMap("room", v1::MAP_FORMAT_PGM_YAML, "room.pgm");
  absl::StatusOr<v1::StaticMap> png = client.GetStaticMap("room", v1::MAP_FORMAT_PNG);
  ASSERT_TRUE(pgm.ok() && png.ok());
  EXPECT_THAT(pgm->yaml(), HasSubstr("image: room.pgm"));
  EXPECT_EQ(pgm->data().substr(0, 2), "P5");
  EXPECT_EQ(png->data().substr(1, 3), "PNG");

  EXPECT_EQ((*server)->Stop(SIGTERM), 0) << (*server)->Output();
  EXPECT_THAT((*server)->Output(), HasSubstr("stopped, data directory closed"));

  auto restarted = ServerProcess::Start(db);
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  client::SemapClient again((*restarted)->address());
  absl::StatusOr<v1::StaticMap> raw2 = again.GetStaticMap("room", v1::MAP_FORMAT_RAW);
  absl::StatusOr<v1::StaticMap> pgm2 = again.GetStaticMap("room", v1::MAP_FORMAT_PGM_YAML, "room.pgm");
  absl::StatusOr<v1::StaticMap> png2 = again.GetStaticMap("room", v1::MAP_FORMAT_PNG);
  ASSERT_TRUE(raw2.ok() && pgm2.ok() && png2.ok());
  EXPECT_EQ(raw2->data(), raw->data());
  EXPECT_EQ(pgm2->data(), pgm->data());
  EXPECT_EQ(pgm2->yaml(), pgm->yaml());
  EXPECT_EQ(png2->data(), png->data());

  absl::StatusOr<v1::MapInfo> info = again.GetMap("room");
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(info->sessions_size(), 1);
  EXPECT_EQ(info->sessions(0).last_sequence(), 8u);
  EXPECT_EQ(info->sessions(0).frames_accepted(), 8u);
  EXPECT_EQ(info->display_name(), "6 x 4 m room");

  // Resending an old frame after the restart is refused; the next new one is taken.
  const std::vector<v1::SensorFrame> more = RoomWireFrames(9, "room");
  const Exchange resumed = StreamAll(again, {frames[2], more[8]});
  ASSERT_EQ(resumed.answers.size(), 2u);
  EXPECT_EQ(resumed.answers[0].frame_rejected().code(), static_cast<int>(grpc::StatusCode::ALREADY_EXISTS));
  EXPECT_EQ(resumed.answers[1].frame_accepted().sequence(), 9u);
}

TEST(MapRoundTrip, AMapLargerThanAnAnswerIsReadByRegions) {
  TempDir dir;
  // The room's map is about 170 x 130 cells; an answer here holds at most 10000.
  auto server = ServerProcess::Start(dir.File("data"), {"--max-map-cells", "10000"});
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  ASSERT_TRUE(client.CreateMap("room", "", 0.0).ok());
  ASSERT_EQ(StreamAll(client, RoomWireFrames(8, "room")).summary.frames_accepted, 8u);

  const absl::StatusOr<v1::StaticMap> whole = client.GetStaticMap("room", v1::MAP_FORMAT_RAW);
  EXPECT_EQ(whole.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(whole.status().message()), HasSubstr("ask for a part with region"));

  v1::GetStaticMapRequest request;
  request.set_site_id("room");
  request.set_format(v1::MAP_FORMAT_RAW);
  request.mutable_region()->mutable_min()->set_x(-1.0);
  request.mutable_region()->mutable_min()->set_y(-1.0);
  request.mutable_region()->mutable_max()->set_x(2.0);
  request.mutable_region()->mutable_max()->set_y(2.0);
  const absl::StatusOr<v1::StaticMap> part = client.GetStaticMap(request);
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_LE(part->width() * part->height(), 10000u);
  EXPECT_EQ(part->data().size(), part->width() * part->height());
  EXPECT_GE(part->origin().x(), -1.05);
  EXPECT_LE(part->origin().x() + part->width() * part->resolution(), 2.05 + 1e-9);

  request.mutable_region()->mutable_min()->set_x(500.0);
  request.mutable_region()->mutable_max()->set_x(501.0);
  EXPECT_EQ(client.GetStaticMap(request).status().code(), absl::StatusCode::kOutOfRange);
  request.mutable_region()->mutable_max()->set_x(std::nan(""));
  const absl::Status nan = client.GetStaticMap(request).status();
  EXPECT_EQ(nan.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(nan.message()), HasSubstr("region.max.x is nan"));
}

TEST(MapRoundTrip, ShutdownWithAnOpenStreamEndsItAndKeepsWhatWasAccepted) {
  TempDir dir;
  const std::string db = dir.File("data");
  auto server = ServerProcess::Start(db, {"--shutdown-grace-ms", "300"});
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  ASSERT_TRUE(client.CreateMap("room", "", 0.0).ok());

  auto stub = v1::Ingest::NewStub(client.channel());
  grpc::ClientContext context;
  auto stream = stub->StreamFrames(&context);
  const std::vector<v1::SensorFrame> frames = RoomWireFrames(5, "room");
  for (const v1::SensorFrame& frame : frames) {
    ASSERT_TRUE(stream->Write(frame));
    v1::PerceptionEvent event;
    do {
      ASSERT_TRUE(stream->Read(&event));  // detections and tracks may follow an acceptance
    } while (!event.has_frame_accepted() || event.frame_accepted().sequence() != frame.sequence());
  }
  // The stream is open and idle when the server is told to stop.
  EXPECT_EQ((*server)->Stop(SIGTERM), 0) << (*server)->Output();
  v1::PerceptionEvent event;
  while (stream->Read(&event)) {
    EXPECT_FALSE(event.has_frame_accepted());  // only what frame 5 caused may still come
  }
  EXPECT_FALSE(stream->Finish().ok());

  auto restarted = ServerProcess::Start(db);
  ASSERT_TRUE(restarted.ok());
  absl::StatusOr<v1::MapInfo> info = client::SemapClient((*restarted)->address()).GetMap("room");
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(info->sessions_size(), 1);
  EXPECT_EQ(info->sessions(0).last_sequence(), 5u);
  EXPECT_GT(info->known_cells(), 5000u);
}

// One file per site (issue 28, item 3): a database made by the last build that kept every
// site in one file is imported at the server's first start, answers as it did, is not
// imported twice; a site backed up while the server runs is, copied into another data
// directory, that server's site.
TEST(MapRoundTrip, ASingleFileDatabaseIsImportedAtFirstStartAndASiteBackedUpMovesAsOneFile) {
  TempDir dir;
  const std::string old_db = dir.File("semap.db");
  std::filesystem::copy_file(std::string(SEMAP_TEST_FIXTURES) + "/single-file-cf788d2.db", old_db);
  const std::string data = dir.File("data");
  auto server = ServerProcess::Start(data, {"--db", old_db});
  ASSERT_TRUE(server.ok()) << server.status();
  EXPECT_THAT((*server)->Output(), HasSubstr("imported 3 sites"));
  auto where_is = [](const std::string& address) {
    return RunProgram(SEMAP_CLI_BINARY, {"--server", address, "where-is", "house", "red armchair"});
  };
  const auto [found, answer] = where_is((*server)->address());
  EXPECT_EQ(found, 0) << answer;
  EXPECT_THAT(answer, HasSubstr("last seen (2.78, 3.36)"));
  client::SemapClient client((*server)->address());
  EXPECT_EQ(client.ListMaps()->maps_size(), 3);
  EXPECT_EQ(StreamAll(client, RoomWireFrames(3, "office-2")).summary.frames_accepted, 3u);
  // Backed up while a robot streams into the very site (frames are stored every 20).
  const std::string backup = dir.File("house-backup.semap");
  {
    std::jthread robot([&] {
      std::size_t next = 0;
      const std::vector<v1::SensorFrame> frames = RoomWireFrames(60, "house", "during-backup");
      client::StreamFrames(*client.channel(), [&]() -> std::optional<v1::SensorFrame> {
        if (next >= frames.size()) return std::nullopt;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return frames[next++];
      });
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto [backed_up, said] = RunProgram(SEMAP_ADMIN_BINARY, {"--data-dir", data, "backup", "house", backup});
    EXPECT_EQ(backed_up, 0) << said;
  }
  EXPECT_EQ((*server)->Stop(SIGTERM), 0) << (*server)->Output();

  auto restarted = ServerProcess::Start(data, {"--db", old_db});
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  EXPECT_THAT((*restarted)->Output(), HasSubstr("was imported into " + data + " before"));
  client::SemapClient again((*restarted)->address());
  absl::StatusOr<v1::MapInfo> office = again.GetMap("office-2");
  ASSERT_TRUE(office.ok()) << office.status();
  EXPECT_EQ(office->sessions_size(), 1) << "what was fed after the import is kept, not imported over";
  const auto [listed, list] = RunProgram(SEMAP_ADMIN_BINARY, {"--data-dir", data, "list"});
  EXPECT_EQ(listed, 0) << list;
  EXPECT_THAT(list, HasSubstr("3 sites, 0 damaged"));

  const std::string moved = dir.File("moved");
  std::filesystem::create_directories(moved + "/sites");
  std::filesystem::copy_file(backup, moved + "/sites/house.semap");
  auto elsewhere = ServerProcess::Start(moved);
  ASSERT_TRUE(elsewhere.ok()) << elsewhere.status();
  const auto [found_again, answer_again] = where_is((*elsewhere)->address());
  EXPECT_EQ(found_again, 0) << answer_again;
  EXPECT_THAT(answer_again, HasSubstr("last seen (2.78, 3.36)"));
  EXPECT_EQ(client::SemapClient((*elsewhere)->address()).ListMaps()->maps_size(), 1);
}

}  // namespace
}  // namespace semap::testing
