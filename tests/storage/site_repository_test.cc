#include "storage/site_repository.h"

#include <gtest/gtest.h>

#include "storage/map_tile_repository.h"

namespace semap::storage {
namespace {

class SiteRepositoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = Database::OpenInMemory();
    ASSERT_TRUE(opened.ok()) << opened.status();
    db_ = std::move(*opened);
    repo_ = std::make_unique<SiteRepository>(*db_);
  }
  std::unique_ptr<Database> db_;
  std::unique_ptr<SiteRepository> repo_;
};

TEST_F(SiteRepositoryTest, CreatesGetsListsAndDeletesSites) {
  ASSERT_TRUE(repo_->Create({"lab", "Lab", 0.05, 10.0}).ok());
  ASSERT_TRUE(repo_->Create({"house", "", 0.1, 11.0}).ok());
  absl::StatusOr<SiteRecord> lab = repo_->Get("lab");
  ASSERT_TRUE(lab.ok());
  EXPECT_EQ(lab->display_name, "Lab");
  EXPECT_DOUBLE_EQ(lab->resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(lab->created_at, 10.0);
  absl::StatusOr<std::vector<SiteRecord>> all = repo_->List();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].site_id, "house");  // by id
  EXPECT_TRUE(repo_->Delete("lab").ok());
  EXPECT_EQ(repo_->Get("lab").status().code(), absl::StatusCode::kNotFound);
}

TEST_F(SiteRepositoryTest, RefusesDuplicatesAndUnknownIds) {
  ASSERT_TRUE(repo_->Create({"lab", "", 0.05, 0}).ok());
  EXPECT_EQ(repo_->Create({"lab", "again", 0.05, 0}).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(repo_->Get("nowhere").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(repo_->Delete("nowhere").code(), absl::StatusCode::kNotFound);
}

TEST_F(SiteRepositoryTest, SessionsRoundTripAndAreReplacedOnSave) {
  ASSERT_TRUE(repo_->Create({"lab", "", 0.05, 0}).ok());
  SessionRecord s;
  s.session_id = "run-1";
  s.robot_id = "r2";
  s.started_at = 5.0;
  s.last_frame_at = 9.0;
  s.frames_accepted = 40;
  s.frames_rejected = 2;
  s.last_sequence = 41;
  s.last_timestamp = 123.25;
  s.defines_map_frame = true;
  s.placed = true;
  s.map_from_odom = Pose2{1.5, -2.0, 0.25};
  s.replay_from = 31;  // a track open since frame 31
  s.tracking = true;
  ASSERT_TRUE(repo_->SaveSessions("lab", {s}).ok());
  s.frames_accepted = 41;
  s.last_sequence = 42;
  ASSERT_TRUE(repo_->SaveSessions("lab", {s}).ok());
  absl::StatusOr<std::vector<SessionRecord>> loaded = repo_->Sessions("lab");
  ASSERT_TRUE(loaded.ok());
  ASSERT_EQ(loaded->size(), 1u);
  EXPECT_EQ((*loaded)[0].robot_id, "r2");
  EXPECT_EQ((*loaded)[0].frames_accepted, 41u);
  EXPECT_EQ((*loaded)[0].frames_rejected, 2u);
  EXPECT_EQ((*loaded)[0].last_sequence, 42u);
  EXPECT_DOUBLE_EQ((*loaded)[0].last_timestamp, 123.25);
  EXPECT_TRUE((*loaded)[0].defines_map_frame);
  EXPECT_TRUE((*loaded)[0].placed);
  EXPECT_DOUBLE_EQ((*loaded)[0].map_from_odom.x, 1.5);
  EXPECT_DOUBLE_EQ((*loaded)[0].map_from_odom.y, -2.0);
  EXPECT_DOUBLE_EQ((*loaded)[0].map_from_odom.theta, 0.25);
  EXPECT_EQ((*loaded)[0].replay_from, 31u);
  EXPECT_TRUE((*loaded)[0].tracking);
}

TEST_F(SiteRepositoryTest, SessionsOfAnUnknownSiteViolateTheForeignKey) {
  SessionRecord s;
  s.session_id = "orphan";
  s.last_timestamp = 0;
  EXPECT_EQ(repo_->SaveSessions("nowhere", {s}).code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(SiteRepositoryTest, DeletingASiteDeletesItsSessionsAndTiles) {
  ASSERT_TRUE(repo_->Create({"lab", "", 0.05, 0}).ok());
  SessionRecord s;
  s.session_id = "run";
  s.last_timestamp = 0;
  ASSERT_TRUE(repo_->SaveSessions("lab", {s}).ok());
  OccupancyGrid grid(OccupancyGrid::Options{});
  OccupancyGrid::TileCells cells{};
  grid.RestoreTile({0, 0}, cells);
  MapTileRepository tiles(*db_);
  ASSERT_TRUE(tiles.SaveTiles("lab", grid, {{0, 0}}, 1.0).ok());

  ASSERT_TRUE(repo_->Delete("lab").ok());
  ASSERT_TRUE(repo_->Create({"lab", "", 0.05, 0}).ok());  // same id, fresh site
  EXPECT_TRUE(repo_->Sessions("lab")->empty());
  OccupancyGrid reloaded(OccupancyGrid::Options{});
  ASSERT_TRUE(tiles.LoadTiles("lab", reloaded).ok());
  EXPECT_EQ(reloaded.TileCount(), 0u);
}

}  // namespace
}  // namespace semap::storage
