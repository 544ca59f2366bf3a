#include "core/mapping/map_render.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace semap {
namespace {

constexpr uint8_t kShadeOccupied = 0;
constexpr uint8_t kShadeFree = 254;
constexpr uint8_t kShadeUnknown = 205;

absl::StatusOr<std::vector<uint8_t>> Encode(const RasterMap& map, const std::string& extension) {
  // Images run top-down; the raster runs bottom-up (y up).
  cv::Mat image(map.height, map.width, CV_8UC1);
  for (int32_t row = 0; row < map.height; ++row) {
    const uint8_t* source = map.shades.data() + static_cast<std::size_t>(map.height - 1 - row) * map.width;
    std::copy(source, source + map.width, image.ptr<uint8_t>(row));
  }
  std::vector<uint8_t> bytes;
  if (!cv::imencode(extension, image, bytes)) {
    return absl::InternalError(absl::StrCat("OpenCV could not encode the map as ", extension));
  }
  return bytes;
}

}  // namespace

std::optional<RasterMap> Rasterise(const OccupancyGrid& grid) {
  const std::optional<CellBounds> bounds = grid.ObservedBounds();
  if (!bounds) return std::nullopt;
  RasterMap map;
  map.width = bounds->width();
  map.height = bounds->height();
  map.resolution = grid.resolution();
  map.origin = grid.CellCorner(bounds->min);
  const std::size_t n = static_cast<std::size_t>(map.width) * map.height;
  map.cells.assign(n, -1);
  map.shades.assign(n, kShadeUnknown);
  for (int32_t y = 0; y < map.height; ++y) {
    for (int32_t x = 0; x < map.width; ++x) {
      const CellIndex cell{bounds->min.x + x, bounds->min.y + y};
      const float l = grid.LogOdds(cell);
      if (std::isnan(l)) continue;
      const std::size_t i = static_cast<std::size_t>(y) * map.width + x;
      map.cells[i] = static_cast<int8_t>(std::lround(100.0f * OccupancyGrid::Probability(l)));
      switch (grid.State(cell)) {
        case CellState::kOccupied: map.shades[i] = kShadeOccupied; break;
        case CellState::kFree: map.shades[i] = kShadeFree; break;
        case CellState::kUnknown: break;
      }
    }
  }
  return map;
}

absl::StatusOr<std::vector<uint8_t>> EncodePgm(const RasterMap& map) { return Encode(map, ".pgm"); }

absl::StatusOr<std::vector<uint8_t>> EncodePng(const RasterMap& map) { return Encode(map, ".png"); }

std::string MapServerYaml(const RasterMap& map, const std::string& image_name) {
  return absl::StrFormat(
      "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.0]\nnegate: 0\n"
      "occupied_thresh: %.3f\nfree_thresh: %.3f\n",
      image_name, map.resolution, map.origin.x(), map.origin.y(), kMapServerOccupiedThreshold,
      kMapServerFreeThreshold);
}

}  // namespace semap
