// Bad input against a real server: every rule of the contract answered with a rejection
// or status that names the field and the rule, the stream going on, nothing half written.

#include <algorithm>
#include <cmath>
#include <chrono>
#include <limits>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "semap/v1/objects.grpc.pb.h"
#include "storage/database.h"
#include "tests/e2e/e2e_support.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

using ::testing::HasSubstr;

class BadInputTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    auto started = ServerProcess::Start(dir_->File("data"), {"--max-message-mb", "4"});
    ASSERT_TRUE(started.ok()) << started.status();
    server_ = started->release();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  void SetUp() override {
    client_ = std::make_unique<client::SemapClient>(server_->address());
    site_ = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ASSERT_TRUE(client_->CreateMap(site_, "", 0.0).ok());
    good_ = RoomWireFrames(3, site_, "s");
    // The first frame is mapped, so what follows can be checked to change nothing.
    ASSERT_EQ(StreamAll(*client_, {good_[0]}).summary.frames_accepted, 1u);
    cells_before_ = client_->GetMap(site_)->known_cells();
  }

  // Streams [bad, good_[1]]: the bad one must be rejected with `code` and a reason holding
  // `reason`, the good one after it accepted, and the map must be as before the bad one.
  void ExpectRejected(const v1::SensorFrame& bad, grpc::StatusCode code, const std::string& reason) {
    const Exchange exchange = StreamAll(*client_, {bad, good_[1]});
    ASSERT_TRUE(exchange.summary.status.ok()) << exchange.summary.status;
    ASSERT_EQ(exchange.answers.size(), 2u);
    ASSERT_TRUE(exchange.answers[0].has_frame_rejected()) << exchange.answers[0].DebugString();
    EXPECT_EQ(exchange.answers[0].frame_rejected().code(), static_cast<int>(code));
    EXPECT_THAT(exchange.answers[0].frame_rejected().reason(), HasSubstr(reason));
    EXPECT_EQ(exchange.answers[0].frame_rejected().sequence(), bad.sequence());
    ASSERT_TRUE(exchange.answers[1].has_frame_accepted()) << exchange.answers[1].DebugString();
  }

  // A frame like good_[1] but broken by `mutate`, checked before good_[1] is applied.
  v1::SensorFrame Broken(const std::function<void(v1::SensorFrame&)>& mutate) {
    v1::SensorFrame frame = good_[1];
    mutate(frame);
    return frame;
  }

  void ExpectMapUnchangedByRejections() {
    // Only good_[1] was applied after the setup's frame: the cells it adds are the
    // difference, which the same frame alone on a fresh site reproduces.
    absl::StatusOr<v1::MapInfo> info = client_->GetMap(site_);
    ASSERT_TRUE(info.ok());
    const std::string control = site_ + "-control";
    ASSERT_TRUE(client_->CreateMap(control, "", 0.0).ok());
    std::vector<v1::SensorFrame> control_frames = {good_[0], good_[1]};
    for (auto& f : control_frames) f.set_site_id(control);
    ASSERT_EQ(StreamAll(*client_, control_frames).summary.frames_accepted, 2u);
    EXPECT_EQ(info->known_cells(), client_->GetMap(control)->known_cells());
    EXPECT_EQ(info->sessions(0).frames_accepted(), 2u);
    EXPECT_EQ(info->sessions(0).frames_rejected(), 1u);
  }

  static TempDir* dir_;
  static ServerProcess* server_;
  std::unique_ptr<client::SemapClient> client_;
  std::string site_;
  std::vector<v1::SensorFrame> good_;
  uint64_t cells_before_ = 0;
};

TempDir* BadInputTest::dir_ = nullptr;
ServerProcess* BadInputTest::server_ = nullptr;

TEST_F(BadInputTest, AScanWithNoRanges) {
  ExpectRejected(Broken([](auto& f) { f.mutable_scan()->clear_ranges(); }), grpc::StatusCode::INVALID_ARGUMENT,
                 "scan.ranges has 0 values");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, ANanRange) {
  ExpectRejected(Broken([](auto& f) { f.mutable_scan()->set_ranges(17, std::nanf("")); }),
                 grpc::StatusCode::INVALID_ARGUMENT, "scan.ranges[17] is nan");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, AnInfiniteRange) {
  ExpectRejected(Broken([](auto& f) { f.mutable_scan()->set_ranges(3, std::numeric_limits<float>::infinity()); }),
                 grpc::StatusCode::INVALID_ARGUMENT, "scan.ranges[3] is inf");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, ANegativeRange) {
  ExpectRejected(Broken([](auto& f) { f.mutable_scan()->set_ranges(0, -2.0f); }),
                 grpc::StatusCode::INVALID_ARGUMENT, "scan.ranges[0] is -2");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, AZeroAngleIncrement) {
  ExpectRejected(Broken([](auto& f) { f.mutable_scan()->set_angle_increment(0.0f); }),
                 grpc::StatusCode::INVALID_ARGUMENT, "scan.angle_increment is 0");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, IntensitiesThatDisagreeWithTheRanges) {
  ExpectRejected(Broken([](auto& f) { f.mutable_scan()->add_intensities(1.0f); }),
                 grpc::StatusCode::INVALID_ARGUMENT, "scan.intensities has 1 values");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, AnRgbdImageWhoseBytesDisagreeWithItsSize) {
  ExpectRejected(Broken([](auto& f) {
                   v1::RgbdFrame* rgbd = f.mutable_rgbd();
                   rgbd->set_width(640);
                   rgbd->set_height(480);
                   rgbd->set_depth(std::string(1000, '\0'));
                   rgbd->set_color(std::string(640 * 480 * 3, '\0'));
                   rgbd->set_fx(525);
                   rgbd->set_fy(525);
                   rgbd->mutable_camera_pose()->set_qw(1);
                 }),
                 grpc::StatusCode::INVALID_ARGUMENT, "rgbd.depth has 1000 bytes; width x height (640 x 480) needs 614400");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, AnAbsurdBeamCount) {
  ExpectRejected(Broken([](auto& f) {
                   f.mutable_scan()->set_angle_increment(1e-5f);
                   f.mutable_scan()->mutable_ranges()->Resize(200000, 1.0f);
                 }),
                 grpc::StatusCode::INVALID_ARGUMENT, "scan.ranges has 200000 values");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, APoseThatWouldStretchTheMapOver200Km) {
  ExpectRejected(Broken([](auto& f) { f.mutable_odometry()->set_x(200000.0); }), grpc::StatusCode::OUT_OF_RANGE,
                 "odometry puts the sensor at (200000");
  ExpectMapUnchangedByRejections();
  // The map is still served.
  EXPECT_TRUE(client_->GetStaticMap(site_, v1::MAP_FORMAT_PNG).ok());
}

TEST_F(BadInputTest, ABeamOf999MetresIsMappedOnlyToTheMappingRange) {
  v1::SensorFrame frame = Broken([](auto& f) {
    f.mutable_scan()->set_range_max(1000.0f);
    f.mutable_scan()->set_ranges(0, 999.0f);
  });
  ASSERT_EQ(StreamAll(*client_, {frame}).summary.frames_accepted, 1u);
  // Cut at 100 m, the beam reads as no return (one alone clears nothing), as on a control
  // site sent the same frame with that beam at no return; at 999 m it would have marked
  // 20000 cells along its way through 300 tiles.
  const std::string control = site_ + "-control";
  ASSERT_TRUE(client_->CreateMap(control, "", 0.0).ok());
  std::vector<v1::SensorFrame> control_frames = {good_[0], good_[1]};
  control_frames[1].mutable_scan()->set_ranges(0, control_frames[1].scan().range_max());
  for (auto& f : control_frames) f.set_site_id(control);
  ASSERT_EQ(StreamAll(*client_, control_frames).summary.frames_accepted, 2u);
  EXPECT_EQ(client_->GetMap(site_)->known_cells(), client_->GetMap(control)->known_cells());
}

TEST_F(BadInputTest, AnAbsurdImageSize) {
  ExpectRejected(Broken([](auto& f) {
                   f.mutable_rgbd()->set_width(100000);
                   f.mutable_rgbd()->set_height(1);
                 }),
                 grpc::StatusCode::INVALID_ARGUMENT, "rgbd.width is 100000");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, AnRgbdFrameWithoutCameraPose) {
  ExpectRejected(Broken([](auto& f) {
                   v1::RgbdFrame* rgbd = f.mutable_rgbd();
                   rgbd->set_width(2);
                   rgbd->set_height(2);
                   rgbd->set_depth(std::string(8, '\0'));
                   rgbd->set_color(std::string(12, '\0'));
                   rgbd->set_fx(525);
                   rgbd->set_fy(525);
                 }),
                 grpc::StatusCode::INVALID_ARGUMENT, "rgbd.camera_pose has a quaternion of norm 0");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, AMissingScan) {
  ExpectRejected(Broken([](auto& f) { f.clear_scan(); }), grpc::StatusCode::INVALID_ARGUMENT,
                 "scan is missing; a frame without a laser scan needs rgbd or map_pose");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, ARobotsOwnPoseThatIsNotANumber) {
  ExpectRejected(Broken([](auto& f) { f.mutable_map_pose()->mutable_pose()->set_x(std::nan("")); }),
                 grpc::StatusCode::INVALID_ARGUMENT, "map_pose.pose.x is nan");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, ARobotsOwnPoseWithoutItsPose) {
  ExpectRejected(Broken([](auto& f) { f.mutable_map_pose()->set_sigma_xy(0.1); }), grpc::StatusCode::INVALID_ARGUMENT,
                 "map_pose.pose is missing");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, ARobotsOwnPoseWithANegativeSigma) {
  ExpectRejected(Broken([](auto& f) {
                   f.mutable_map_pose()->mutable_pose()->set_x(1.0);
                   f.mutable_map_pose()->set_sigma_theta(-1.0);
                 }),
                 grpc::StatusCode::INVALID_ARGUMENT, "map_pose.sigma_theta is -1; a standard deviation must be >= 0");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, AnUnknownSite) {
  ExpectRejected(Broken([](auto& f) { f.set_site_id("nowhere"); }), grpc::StatusCode::NOT_FOUND,
                 "site 'nowhere' does not exist");
  absl::StatusOr<v1::MapInfo> info = client_->GetMap(site_);
  EXPECT_EQ(info->sessions(0).frames_accepted(), 2u);
}

TEST_F(BadInputTest, AReplayedSequenceNumber) {
  ExpectRejected(good_[0], grpc::StatusCode::ALREADY_EXISTS, "sequence 1 is not after the last accepted sequence 1");
  ExpectMapUnchangedByRejections();
}

TEST_F(BadInputTest, AFrameOverTheMessageLimitEndsOnlyItsStream) {
  v1::SensorFrame huge = Broken([](auto& f) { f.mutable_rgbd()->set_color(std::string(5 << 20, '\x7f')); });
  const Exchange exchange = StreamAll(*client_, {huge});
  EXPECT_EQ(exchange.summary.status.code(), absl::StatusCode::kResourceExhausted) << exchange.summary.status;
  EXPECT_TRUE(exchange.events.empty());
  // The server goes on serving, and the site is as it was.
  EXPECT_EQ(*client_->Health(), "SERVING");
  EXPECT_EQ(StreamAll(*client_, {good_[1]}).summary.frames_accepted, 1u);
  EXPECT_EQ(client_->GetMap(site_)->sessions(0).frames_accepted(), 2u);
}

TEST_F(BadInputTest, MapsCallsWithBadArguments) {
  EXPECT_EQ(client_->GetStaticMap("nowhere", v1::MAP_FORMAT_PNG).status().code(), absl::StatusCode::kNotFound);
  const absl::Status bad_id = client_->GetMap("../etc/passwd").status();
  EXPECT_EQ(bad_id.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad_id.message()), HasSubstr("site_id contains '/'"));
  const absl::Status bad_resolution = client_->CreateMap(site_ + "-x", "", 7.0).status();
  EXPECT_EQ(bad_resolution.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad_resolution.message()), HasSubstr("resolution is 7"));
  EXPECT_EQ(client_->CreateMap(site_, "", 0.0).status().code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(client_->DeleteMap("nowhere").code(), absl::StatusCode::kNotFound);
  ASSERT_TRUE(client_->CreateMap(site_ + "-empty", "", 0.0).ok());
  const absl::Status empty = client_->GetStaticMap(site_ + "-empty", v1::MAP_FORMAT_PGM_YAML).status();
  EXPECT_EQ(empty.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(empty.message()), HasSubstr("no mapped cells yet"));
  const absl::Status long_name = client_->CreateMap(site_ + "-y", std::string(300, 'n'), 0.0).status();
  EXPECT_EQ(long_name.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(long_name.message()), HasSubstr("display_name has 300 characters"));
  v1::GetStaticMapRequest request;
  request.set_site_id(site_);
  request.set_format(static_cast<v1::MapFormat>(99));
  const absl::Status bad_format = client_->GetStaticMap(request).status();
  EXPECT_EQ(bad_format.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad_format.message()), HasSubstr("format is 99"));
  request.set_format(v1::MAP_FORMAT_PGM_YAML);
  request.set_image_name("map.pgm\nimage: /etc/passwd");
  EXPECT_EQ(client_->GetStaticMap(request).status().code(), absl::StatusCode::kInvalidArgument);
  const absl::Status long_session = client_->GetMap(site_, std::string(200, 's')).status();
  EXPECT_EQ(long_session.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(long_session.message()), HasSubstr("session_id has 200 characters"));
  // The site goes on: one session asked for by id, the count of all of them.
  absl::StatusOr<v1::MapInfo> one = client_->GetMap(site_, "s");
  ASSERT_TRUE(one.ok()) << one.status();
  ASSERT_EQ(one->sessions_size(), 1);
  EXPECT_EQ(one->sessions(0).durable_sequence(), 1u);
  EXPECT_EQ(one->sessions_total(), 1u);
  EXPECT_EQ(client_->GetMap(site_, "unknown")->sessions_size(), 0);
}

TEST(StreamLimits, StreamsBeyondMaxStreamsAreRefusedWhileTheOthersAndShortCallsAreServed) {
  TempDir dir;
  // A long --yield-silent-s: the first stream, silent once answered, keeps its place.
  auto server = ServerProcess::Start(dir.File("data"), {"--max-streams", "1", "--yield-silent-s", "600"});
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  ASSERT_TRUE(client.CreateMap("lab", "", 0.0).ok());
  const std::vector<v1::SensorFrame> frames = RoomWireFrames(3, "lab");
  auto ingest = v1::Ingest::NewStub(client.channel());
  grpc::ClientContext first_context;
  auto first = ingest->StreamFrames(&first_context);
  ASSERT_TRUE(first->Write(frames[0]));
  v1::PerceptionEvent event;
  ASSERT_TRUE(first->Read(&event));  // the first stream is being served
  const Exchange refused = StreamAll(client, {frames[1]});
  EXPECT_EQ(refused.summary.status.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(refused.summary.status.message()), HasSubstr("at most 1 streams at once (--max-streams)"));
  EXPECT_TRUE(client.GetMap("lab").ok());  // short calls are still served
  first->WritesDone();
  while (first->Read(&event)) {
  }
  EXPECT_TRUE(first->Finish().ok());
  EXPECT_EQ(StreamAll(client, {frames[1]}).summary.frames_accepted, 1u);  // the slot is free again
}

// Calls that hold a place and do nothing with it: on gRPC's callback API they hold no
// thread, watchers have places of their own, and a stream whose robot has sent nothing
// for --yield-silent-s gives its place to a robot that needs it.
TEST(StreamLimits, SilentStreamsAndWatchersThatNeverReadDoNotKeepARobotOut) {
  TempDir dir;
  auto server = ServerProcess::Start(dir.File("data"), {"--yield-silent-s", "1"});
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  ASSERT_TRUE(client.CreateMap("lab", "", 0.0).ok());
  constexpr int kPlaces = 64;  // --max-streams and --max-watchers by default
  auto ingest = v1::Ingest::NewStub(client.channel());
  auto objects = v1::Objects::NewStub(client.channel());
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::ClientReaderWriter<v1::SensorFrame, v1::PerceptionEvent>>> silent;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::ObjectEvent>>> not_reading;
  v1::WatchEventsRequest watch;
  watch.set_site_id("lab");
  for (int i = 0; i < kPlaces; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    silent.push_back(ingest->StreamFrames(contexts.back().get()));
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    not_reading.push_back(objects->WatchEvents(contexts.back().get(), watch));
    // In place before the next is asked for: on a busy machine the server could otherwise
    // seat the extra watcher below before the last of these (it then hears nothing until
    // its deadline).
    not_reading.back()->WaitForInitialMetadata();
  }
  // Every place is taken: another watcher is refused...
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));  // fails, not hangs
    auto extra = objects->WatchEvents(&context, watch);
    v1::ObjectEvent event;
    EXPECT_FALSE(extra->Read(&event));
    const grpc::Status refused = extra->Finish();
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
    EXPECT_THAT(refused.error_message(), HasSubstr("at most 64 watchers at once (--max-watchers)"));
  }
  // ...but once the silent streams have been silent long enough, a robot is served.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const std::vector<v1::SensorFrame> frames = RoomWireFrames(3, "lab");
  const Exchange robot = StreamAll(client, frames);
  EXPECT_TRUE(robot.summary.status.ok()) << robot.summary.status;
  EXPECT_EQ(robot.summary.frames_accepted, frames.size());
  for (auto& context : contexts) context->TryCancel();
  for (auto& stream : silent) (void)stream->Finish();
  for (auto& reader : not_reading) (void)reader->Finish();
}

// Two sites streamed into a data directory and the server stopped: what the tests below
// damage.
void MakeTwoSites(const std::string& data_dir) {
  auto server = ServerProcess::Start(data_dir);
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  for (const std::string site : {"good", "bad"}) {
    ASSERT_TRUE(client.CreateMap(site, "", 0.0).ok());
    ASSERT_TRUE(StreamAll(client, RoomWireFrames(4, site)).summary.status.ok());
  }
  EXPECT_EQ((*server)->Stop(SIGTERM), 0) << (*server)->Output();
}

// A site's frames are each rejected with `code`, the reason saying `why`.
void ExpectSiteRefused(client::SemapClient& client, const std::string& site, absl::StatusCode code,
                       const std::string& why) {
  const Exchange refused = StreamAll(client, RoomWireFrames(2, site, "refused"));
  ASSERT_EQ(refused.answers.size(), 2u);
  for (const v1::PerceptionEvent& answer : refused.answers) {
    ASSERT_TRUE(answer.has_frame_rejected());
    EXPECT_EQ(answer.frame_rejected().code(), static_cast<int>(code));
    EXPECT_THAT(answer.frame_rejected().reason(), HasSubstr(why));
  }
}

// One file per site (issue 28, item 3): a damaged site's file fails that site's calls with
// DATA_LOSS naming the file, is not written to, and the other sites are served.
// (Storage tests cover a file that is not SQLite at all.)
TEST(CorruptDatabase, ADamagedSiteFileFailsOnlyItsOwnSiteAndIsLeftAsItWas) {
  TempDir dir;
  const std::string data = dir.File("data");
  MakeTwoSites(data);
  // Its header and schema page intact, every page after them overwritten: a file that
  // opens as SQLite and fails the integrity check.
  const std::string bad = data + "/sites/bad.semap";
  std::string damaged = ReadFileBytes(bad);
  constexpr std::size_t kPageSize = 4096;  // SQLite's default, semap's
  ASSERT_GT(damaged.size(), 2 * kPageSize);
  std::fill(damaged.begin() + kPageSize, damaged.end(), '\x13');
  WriteFileBytes(bad, damaged);
  const std::string garbage = damaged;
  auto server = ServerProcess::Start(data);
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  ExpectSiteRefused(client, "bad", absl::StatusCode::kDataLoss, bad);
  const Exchange served = StreamAll(client, RoomWireFrames(3, "good", "second"));
  EXPECT_TRUE(served.summary.status.ok()) << served.summary.status;
  EXPECT_EQ(served.summary.frames_accepted, 3u);
  absl::StatusOr<v1::ListMapsResponse> listed = client.ListMaps();
  ASSERT_TRUE(listed.ok()) << listed.status();
  EXPECT_EQ(listed->maps_size(), 2) << "the damaged site is still listed, to be repaired or deleted";
  EXPECT_EQ((*server)->Stop(SIGTERM), 0) << (*server)->Output();
  EXPECT_EQ(ReadFileBytes(bad), garbage);  // nothing was written into it
}

TEST(CorruptDatabase, ADamagedCatalogueStopsTheServerNamingTheFile) {
  TempDir dir;
  const std::string data = dir.File("data");
  MakeTwoSites(data);
  const std::string catalogue = data + "/catalogue.semap";
  const std::string garbage = std::string("SQLite format 3") + std::string(5000, '\x13');
  WriteFileBytes(catalogue, garbage);
  const auto [code, output] = RunServerToExit({"--data-dir", data, "--listen", "127.0.0.1:0"});
  EXPECT_EQ(code, 2);
  EXPECT_THAT(output, HasSubstr(catalogue));
  EXPECT_THAT(output, HasSubstr("DATA_LOSS"));
  EXPECT_EQ(ReadFileBytes(catalogue), garbage);
}

// Writes into a database file as another program would, without semap's migrations.
void ExecuteSql(const std::string& path, const std::string& sql) {
  absl::StatusOr<std::unique_ptr<storage::Database>> db = storage::Database::OpenUnmigrated(path);
  ASSERT_TRUE(db.ok()) << db.status();
  ASSERT_TRUE((*db)->WriteTransaction([&] { return (*db)->Execute(sql); }).ok());
}

TEST(CorruptDatabase, AnotherApplicationsDatabaseToImportAndANewerSiteFileAreRefusedAndLeftUntouched) {
  TempDir dir;
  // Another application's SQLite file given to import.
  const std::string foreign = dir.File("foreign.db");
  ExecuteSql(foreign, "CREATE TABLE invoices (id INTEGER)");
  const std::string before = ReadFileBytes(foreign);
  const auto [code, output] = RunServerToExit({"--data-dir", dir.File("fresh"), "--db", foreign});
  EXPECT_EQ(code, 2);
  EXPECT_THAT(output, HasSubstr("is an SQLite database of another application"));
  EXPECT_EQ(ReadFileBytes(foreign), before);
  // A site's file from a newer build: that site is refused, the others served.
  const std::string data = dir.File("data");
  MakeTwoSites(data);
  const std::string newer = data + "/sites/bad.semap";
  ExecuteSql(newer, "INSERT INTO schema_version VALUES (999, 'future', 0)");
  const std::string stored = ReadFileBytes(newer);
  auto server = ServerProcess::Start(data);
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  ExpectSiteRefused(client, "bad", absl::StatusCode::kFailedPrecondition,
                    "schema version 999 but this build knows only up to");
  EXPECT_EQ(StreamAll(client, RoomWireFrames(1, "good", "second")).summary.frames_accepted, 1u);
  EXPECT_EQ((*server)->Stop(SIGTERM), 0) << (*server)->Output();
  EXPECT_EQ(ReadFileBytes(newer), stored);
}

}  // namespace
}  // namespace semap::testing
