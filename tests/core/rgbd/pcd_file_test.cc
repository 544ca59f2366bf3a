// Reading PCD files: the real clouds of ../shared/data, and files that are not what they say.

#include "core/rgbd/pcd_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace semap {
namespace {

TEST(PcdFile, ReadsAnOrganisedKinectCloudLeavingOutPointsWithoutDepth) {
  absl::StatusOr<ColouredCloud> cloud = LoadPcd(std::string(SEMAP_DATA_DIR) + "/milk_cartoon_all_small_clorox.pcd");
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(cloud->size(), 241407u);  // SOURCES.md: 307200 pixels, 241407 with finite xyz
}

TEST(PcdFile, KeepsAnOrganisedCloudOnItsPixelGrid) {
  absl::StatusOr<OrganisedCloud> cloud =
      LoadOrganisedPcd(std::string(SEMAP_DATA_DIR) + "/milk_cartoon_all_small_clorox.pcd");
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(cloud->width, 640u);
  EXPECT_EQ(cloud->height, 480u);
  ASSERT_EQ(cloud->points.size(), 307200u);
  const auto with_depth = std::count_if(cloud->points.begin(), cloud->points.end(),
                                        [](const ColouredPoint& p) { return std::isfinite(p.position.z()); });
  EXPECT_EQ(with_depth, 241407);
  // A pixel right of the centre of the image looks right of the camera's axis (+x).
  const ColouredPoint& centre_right = cloud->points[240 * 640 + 600];
  ASSERT_TRUE(std::isfinite(centre_right.position.z()));  // carpet
  EXPECT_GT(centre_right.position.x(), 0.0f);
  const absl::Status unorganised = LoadOrganisedPcd(std::string(SEMAP_DATA_DIR) + "/milk.pcd").status();
  EXPECT_EQ(unorganised.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(unorganised.message().find("unorganised cloud (HEIGHT 1, 13704 points)"), std::string_view::npos)
      << unorganised;
}

TEST(PcdFile, NamesWhatIsWrongWithAFile) {
  testing::TempDir dir;
  EXPECT_EQ(LoadPcd(dir.File("missing.pcd")).status().code(), absl::StatusCode::kNotFound);
  const std::string junk = dir.File("junk.pcd");
  std::ofstream(junk) << "this is not a point cloud\n";
  const absl::Status bad = LoadPcd(junk).status();
  EXPECT_EQ(bad.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.message().find("junk.pcd"), std::string_view::npos) << bad;
  // A real file cut short (a copy that stopped half way).
  for (const char* name : {"milk.pcd", "office1.pcd"}) {
    std::ifstream whole(std::string(SEMAP_DATA_DIR) + "/" + name, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(whole)), std::istreambuf_iterator<char>());
    const std::string cut = dir.File(std::string("cut_") + name);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    const absl::Status s = LoadPcd(cut).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << name << ": " << s;
  }
  // The size is checked before the points are read.
  const absl::Status big = LoadPcd(std::string(SEMAP_DATA_DIR) + "/five_people.pcd", 1000).status();
  EXPECT_EQ(big.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(big.message().find("307200 points"), std::string_view::npos) << big;
}

}  // namespace
}  // namespace semap
