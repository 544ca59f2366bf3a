#include "core/mapping/map_render.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace semap {
namespace {

using ::testing::HasSubstr;

// A grid with exactly three observed cells: free (0, 0), occupied (3, 0), and (0, 2)
// undecided.
OccupancyGrid SmallGrid() {
  OccupancyGrid grid(OccupancyGrid::Options{});
  OccupancyGrid::TileCells cells;
  cells.fill(std::numeric_limits<float>::quiet_NaN());
  cells[0] = -2.0f;
  cells[3] = 2.0f;
  cells[2 * OccupancyGrid::kTileSide] = 0.0f;
  grid.RestoreTile({0, 0}, cells);
  return grid;
}

TEST(MapRender, NothingObservedGivesNoRaster) {
  EXPECT_FALSE(Rasterise(OccupancyGrid(OccupancyGrid::Options{})).has_value());
}

TEST(MapRender, RasterCoversTheObservedCellsInTheOccupancyGridConvention) {
  const std::optional<RasterMap> map = Rasterise(SmallGrid());
  ASSERT_TRUE(map.has_value());
  EXPECT_EQ(map->width, 4);
  EXPECT_EQ(map->height, 3);
  EXPECT_DOUBLE_EQ(map->origin.x(), 0.0);
  EXPECT_EQ(map->cells[0], 12);   // p(-2) = 0.119
  EXPECT_EQ(map->cells[3], 88);   // p(2) = 0.881
  EXPECT_EQ(map->cells[8], 50);   // row 2, column 0
  EXPECT_EQ(map->cells[1], -1);   // never observed
  EXPECT_EQ(map->shades[0], 254);
  EXPECT_EQ(map->shades[3], 0);
  EXPECT_EQ(map->shades[8], 205);
  EXPECT_EQ(map->shades[1], 205);
}

TEST(MapRender, ImagesPutTheHighestRowOnTop) {
  const std::optional<RasterMap> map = Rasterise(SmallGrid());
  ASSERT_TRUE(map.has_value());
  for (auto encode : {&EncodePgm, &EncodePng}) {
    absl::StatusOr<std::vector<uint8_t>> bytes = encode(*map);
    ASSERT_TRUE(bytes.ok()) << bytes.status();
    const cv::Mat image = cv::imdecode(*bytes, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(image.rows, 3);
    ASSERT_EQ(image.cols, 4);
    EXPECT_EQ(image.at<uint8_t>(2, 0), 254);  // cell (0, 0) at the bottom left
    EXPECT_EQ(image.at<uint8_t>(2, 3), 0);
    EXPECT_EQ(image.at<uint8_t>(0, 0), 205);
  }
  const absl::StatusOr<std::vector<uint8_t>> pgm = EncodePgm(*map);
  ASSERT_TRUE(pgm.ok());
  EXPECT_EQ(std::string(pgm->begin(), pgm->begin() + 2), "P5");  // binary PGM, as map_server reads
}

// A thing standing on a table is drawn as a square, one on the floor as a dot: the
// square's corner is coloured, the dot's bounding corner is still the free floor.
TEST(MapRender, AThingOnASurfaceIsASquareAndOneOnTheFloorADot) {
  OccupancyGrid grid(OccupancyGrid::Options{});
  OccupancyGrid::TileCells cells;
  cells.fill(-2.0f);  // all free
  grid.RestoreTile({0, 0}, cells);
  const std::optional<RasterMap> map = Rasterise(grid);
  ASSERT_TRUE(map.has_value());
  const double r = map->resolution;
  const std::vector<MapMark> marks = {{{10 * r, 20 * r}, "", false, false}, {{30 * r, 20 * r}, "", false, true}};
  absl::StatusOr<std::vector<uint8_t>> bytes = EncodeMarkedPng(*map, marks, kMarkedMapScale);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  const cv::Mat image = cv::imdecode(*bytes, cv::IMREAD_COLOR);
  const int s = kMarkedMapScale, row = (map->height - 20) * s, corner = 2 * s;
  auto free_floor = [&](int x, int y) { return image.at<cv::Vec3b>(y, x) == cv::Vec3b(254, 254, 254); };
  EXPECT_FALSE(free_floor(10 * s, row)) << "the dot's centre";
  EXPECT_TRUE(free_floor(10 * s + corner, row + corner)) << "beyond the dot";
  EXPECT_FALSE(free_floor(30 * s, row)) << "the square's centre";
  EXPECT_FALSE(free_floor(30 * s + corner, row + corner)) << "the square's corner";
}

TEST(MapRender, YamlFollowsTheMapServerConvention) {
  const std::string yaml = MapServerYaml(*Rasterise(SmallGrid()), "room.pgm");
  EXPECT_THAT(yaml, HasSubstr("image: room.pgm\n"));
  EXPECT_THAT(yaml, HasSubstr("resolution: 0.050000\n"));
  EXPECT_THAT(yaml, HasSubstr("origin: [0.000000, 0.000000, 0.0]\n"));
  EXPECT_THAT(yaml, HasSubstr("negate: 0\n"));
  EXPECT_THAT(yaml, HasSubstr("occupied_thresh: 0.650\nfree_thresh: 0.196\n"));
}

}  // namespace
}  // namespace semap
