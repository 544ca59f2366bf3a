// Maps in process, on a registry with small limits.

#include "server/maps_service.h"

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "robot-agent/sim/room_scenario.h"
#include "tests/support/temp_dir.h"

namespace semap::server {
namespace {

TEST(MapsService, ListMapsListsEverySiteEvenWhenOneCannotBeLoadedNow) {
  testing::TempDir data_dir;
  auto db = storage::SiteDirectory::Open(data_dir.path());
  ASSERT_TRUE(db.ok());
  SiteRegistry::Options options;
  options.max_loaded_sites = 1;
  SiteRegistry registry(**db, options);
  for (const char* id : {"first", "second"}) ASSERT_TRUE(registry.CreateSite(id, "", 0.0).ok());
  sim::RoomScenario room;
  room.frames = 2;
  ASSERT_TRUE(registry.Ingest(sim::RoomFrames(room, "first", "run")[0]).ok());  // holds the one place
  const CallAuthoriser open;
  MapsService maps(registry, MapsService::Options{}, open);
  grpc::ServerBuilder builder;
  builder.RegisterService(&maps);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  auto maps_client = v1::Maps::NewStub(server->InProcessChannel(grpc::ChannelArguments()));
  grpc::ClientContext context;
  v1::ListMapsResponse listed;
  ASSERT_TRUE(maps_client->ListMaps(&context, v1::ListMapsRequest(), &listed).ok());
  ASSERT_EQ(listed.maps_size(), 2);
  EXPECT_EQ(listed.maps(0).site_id(), "first");
  EXPECT_TRUE(listed.maps(0).unavailable().empty());
  EXPECT_EQ(listed.maps(0).sessions_size(), 1);
  EXPECT_EQ(listed.maps(1).site_id(), "second");
  EXPECT_THAT(listed.maps(1).unavailable(), ::testing::HasSubstr("RESOURCE_EXHAUSTED"));
  EXPECT_DOUBLE_EQ(listed.maps(1).resolution(), 0.05);
  server->Shutdown();
}

}  // namespace
}  // namespace semap::server
