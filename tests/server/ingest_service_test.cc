// Ingest.StreamFrames in process, on a database whose writes a test can fail: a store
// that fails ends the stream with a status the robot can act on, and durable_sequence
// never runs ahead of what is on disk.

#include "server/ingest_service.h"

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <thread>

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "client/semap_client.h"
#include "robot-agent/frame_to_proto.h"
#include "robot-agent/sim/room_scenario.h"
#include "server/maps_service.h"
#include "tests/support/temp_dir.h"

namespace semap::server {
namespace {

using ::testing::HasSubstr;

class IngestServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = std::move(*storage::SiteDirectory::Open(data_dir_.path()));
    SiteRegistry::Options options;
    options.flush_every_frames = 2;
    registry_ = std::make_unique<SiteRegistry>(*db_, options);
    ASSERT_TRUE(registry_->CreateSite("lab", "", 0.0).ok());
    ASSERT_TRUE(registry_->CreateSite("hall", "", 0.0).ok());
    ingest_ = std::make_unique<IngestService>(
        IngestService::Shared{*registry_, stopping_, open_, streams_, pool_, site_queues_});
    maps_ = std::make_unique<MapsService>(*registry_, MapsService::Options{}, open_);
    grpc::ServerBuilder builder;
    builder.RegisterService(ingest_.get());
    builder.RegisterService(maps_.get());
    server_ = builder.BuildAndStart();
    channel_ = server_->InProcessChannel(grpc::ChannelArguments());
    sim::RoomScenario room;
    room.frames = 8;
    for (const SensorFrame& f : sim::RoomFrames(room, "lab", "tour")) frames_.push_back(agent::ToProto(f));
    for (const SensorFrame& f : sim::RoomFrames(room, "hall", "tour")) hall_frames_.push_back(agent::ToProto(f));
  }
  void TearDown() override { server_->Shutdown(); }

  client::StreamSummary Stream(std::size_t from, std::size_t to) {
    std::size_t next = from;
    return client::StreamFrames(*channel_, [&]() -> std::optional<v1::SensorFrame> {
      if (next >= to) return std::nullopt;
      return frames_[next++];
    });
  }

  v1::SessionInfo Session() {
    grpc::ClientContext context;
    v1::GetMapRequest request;
    request.set_site_id("lab");
    v1::MapInfo info;
    EXPECT_TRUE(v1::Maps::NewStub(channel_)->GetMap(&context, request, &info).ok());
    return info.sessions(0);
  }

  testing::TempDir data_dir_;
  std::unique_ptr<storage::SiteDirectory> db_;
  std::unique_ptr<SiteRegistry> registry_;
  std::atomic<bool> stopping_{false};
  const CallAuthoriser open_;  // no tokens: every call allowed
  WorkPool pool_{2};
  SerialQueues site_queues_{pool_, 1};  // a site holds one frame waiting beside the one in hand
  StreamRoster streams_{StreamRoster::Options{}};
  std::unique_ptr<IngestService> ingest_;
  std::unique_ptr<MapsService> maps_;
  std::unique_ptr<grpc::Server> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::vector<v1::SensorFrame> frames_, hall_frames_;
};

TEST_F(IngestServiceTest, AStoreThatFailsEndsTheStreamUnavailableAndDurableStandsStill) {
  const client::StreamSummary first = Stream(0, 2);
  ASSERT_TRUE(first.status.ok()) << first.status;
  EXPECT_EQ(first.durable_sequence, 2u);

  db_->write_faults().Arm(1, absl::ResourceExhaustedError("disk full (injected)"));
  const client::StreamSummary failed = Stream(2, 8);
  EXPECT_EQ(failed.status.code(), absl::StatusCode::kUnavailable) << failed.status;
  EXPECT_THAT(std::string(failed.status.message()), HasSubstr("disk full (injected)"));
  EXPECT_THAT(std::string(failed.status.message()), HasSubstr("resume after durable_sequence"));
  // The stream ended at the first frame whose store failed (the second of the batch).
  EXPECT_EQ(failed.frames_accepted, 2u);
  EXPECT_EQ(failed.durable_sequence, 2u);
  const v1::SessionInfo held = Session();
  EXPECT_EQ(held.last_sequence(), 4u);     // applied in memory
  EXPECT_EQ(held.durable_sequence(), 2u);  // not on disk: the robot keeps 3 and 4

  db_->write_faults().Disarm();
  const client::StreamSummary resumed = Stream(4, 8);
  ASSERT_TRUE(resumed.status.ok()) << resumed.status;
  EXPECT_EQ(resumed.frames_accepted, 4u);
  EXPECT_EQ(Session().durable_sequence(), 8u);
}

TEST_F(IngestServiceTest, AStoreThatFailsAtStreamEndIsReportedNotSwallowed) {
  // One frame: no batch is due, so only the store at the stream's end writes.
  db_->write_faults().Arm(1, absl::UnavailableError("I/O error (injected)"));
  const client::StreamSummary failed = Stream(0, 1);
  EXPECT_EQ(failed.frames_accepted, 1u);
  EXPECT_EQ(failed.status.code(), absl::StatusCode::kUnavailable) << failed.status;
  EXPECT_THAT(std::string(failed.status.message()), HasSubstr("I/O error (injected)"));
  EXPECT_EQ(Session().durable_sequence(), 0u);
  db_->write_faults().Disarm();
  ASSERT_TRUE(registry_->Flush("lab").ok());
  EXPECT_EQ(Session().durable_sequence(), 1u);
}

// A stream's next frame is read only once its last is answered, so a robot holds at most
// one frame on the server. With the work pool held busy, one robot's frame waits in the
// site's queue (one may wait here); a second robot's frame for that site finds the queue
// full and its stream is ended RESOURCE_EXHAUSTED; the first is served once the pool is free.
TEST_F(IngestServiceTest, AFullSiteQueueEndsTheStreamThatBringsOneMore) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  for (int thread = 0; thread < 2; ++thread) pool_.Post([released] { released.wait(); });
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto ingest = v1::Ingest::NewStub(channel_);
  auto waiting = ingest->StreamFrames(&context);
  ASSERT_TRUE(waiting->Write(frames_[0]));
  const auto patience = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (site_queues_.queued("lab") == 0 && std::chrono::steady_clock::now() < patience) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(site_queues_.queued("lab"), 1u);
  v1::SensorFrame other = frames_[0];
  other.set_session_id("second");
  // Its end runs on the pool too, so its status comes once the pool is free again.
  std::future<client::StreamSummary> refused = std::async(std::launch::async, [&] {
    return client::StreamFrames(*channel_, [&, sent = false]() mutable -> std::optional<v1::SensorFrame> {
      if (sent) return std::nullopt;
      sent = true;
      return other;
    });
  });
  while (site_queues_.refused() == 0 && std::chrono::steady_clock::now() < patience) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(site_queues_.refused(), 1u);
  EXPECT_EQ(site_queues_.queued("lab"), 1u);  // the first robot's frame still waits
  release.set_value();
  const client::StreamSummary summary = refused.get();
  EXPECT_EQ(summary.status.code(), absl::StatusCode::kResourceExhausted) << summary.status;
  EXPECT_THAT(std::string(summary.status.message()), HasSubstr("site 'lab' has 1 frames of other streams waiting"));
  EXPECT_EQ(summary.frames_accepted, 0u);
  v1::PerceptionEvent event;
  ASSERT_TRUE(waiting->Read(&event));
  EXPECT_TRUE(event.has_frame_accepted());
  waiting->WritesDone();
  while (waiting->Read(&event)) {
  }
  EXPECT_TRUE(waiting->Finish().ok());
}

}  // namespace
}  // namespace semap::server
