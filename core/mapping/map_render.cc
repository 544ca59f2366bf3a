#include "core/mapping/map_render.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace semap {
namespace {

constexpr uint8_t kShadeOccupied = 0;
constexpr uint8_t kShadeFree = 254;
constexpr uint8_t kShadeUnknown = 205;

// Images run top-down; the raster runs bottom-up (y up).
cv::Mat TopDown(const RasterMap& map) {
  cv::Mat image(map.height, map.width, CV_8UC1);
  for (int32_t row = 0; row < map.height; ++row) {
    const uint8_t* source = map.shades.data() + static_cast<std::size_t>(map.height - 1 - row) * map.width;
    std::copy(source, source + map.width, image.ptr<uint8_t>(row));
  }
  return image;
}

absl::StatusOr<std::vector<uint8_t>> Encode(const RasterMap& map, const std::string& extension) {
  const cv::Mat image = TopDown(map);
  std::vector<uint8_t> bytes;
  if (!cv::imencode(extension, image, bytes)) {
    return absl::InternalError(absl::StrCat("OpenCV could not encode the map as ", extension));
  }
  return bytes;
}

}  // namespace

std::optional<CellBounds> RasterBounds(const OccupancyGrid& grid, const std::optional<CellBounds>& window) {
  std::optional<CellBounds> bounds = grid.ObservedBounds();
  if (!bounds || !window) return bounds;
  bounds->min = {std::max(bounds->min.x, window->min.x), std::max(bounds->min.y, window->min.y)};
  bounds->max = {std::min(bounds->max.x, window->max.x), std::min(bounds->max.y, window->max.y)};
  if (bounds->width() <= 0 || bounds->height() <= 0) return std::nullopt;
  return bounds;
}

std::optional<RasterMap> Rasterise(const OccupancyGrid& grid, const std::optional<CellBounds>& window) {
  const std::optional<CellBounds> bounds = RasterBounds(grid, window);
  if (!bounds) return std::nullopt;
  return RasteriseCells(grid, *bounds);
}

RasterMap RasteriseCells(const OccupancyGrid& grid, const CellBounds& bounds) {
  RasterMap map;
  map.width = bounds.width();
  map.height = bounds.height();
  map.resolution = grid.resolution();
  map.origin = grid.CellCorner(bounds.min);
  const std::size_t n = static_cast<std::size_t>(map.width) * map.height;
  map.cells.assign(n, -1);
  map.shades.assign(n, kShadeUnknown);
  for (int32_t y = 0; y < map.height; ++y) {
    for (int32_t x = 0; x < map.width; ++x) {
      const CellIndex cell{bounds.min.x + x, bounds.min.y + y};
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

absl::StatusOr<std::vector<uint8_t>> EncodeMarkedPng(const RasterMap& map, const std::vector<MapMark>& marks,
                                                     int scale) {
  const cv::Scalar plain(200, 90, 30), highlighted(30, 30, 220);  // BGR: blue, red
  const double font_scale = 0.4;
  cv::Mat grey, image;
  cv::resize(TopDown(map), grey, cv::Size(), scale, scale, cv::INTER_NEAREST);
  cv::cvtColor(grey, image, cv::COLOR_GRAY2BGR);
  for (const MapMark& mark : marks) {
    const Eigen::Vector2d cell = (mark.position - map.origin) / map.resolution;
    const cv::Point at(static_cast<int>(cell.x() * scale), static_cast<int>((map.height - cell.y()) * scale));
    const cv::Scalar colour = mark.highlighted ? highlighted : plain;
    if (mark.raised) {
      const cv::Point half(2 * scale, 2 * scale);
      cv::rectangle(image, at - half, at + half, colour, cv::FILLED, cv::LINE_AA);
    } else {
      cv::circle(image, at, 2 * scale, colour, cv::FILLED, cv::LINE_AA);
    }
    cv::putText(image, mark.caption, at + cv::Point(3 * scale, -2 * scale), cv::FONT_HERSHEY_SIMPLEX, font_scale,
                colour, 1, cv::LINE_AA);
  }
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes)) return absl::InternalError("OpenCV could not encode the marked map");
  return bytes;
}

std::string MapServerYaml(const RasterMap& map, const std::string& image_name) {
  return absl::StrFormat(
      "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.0]\nnegate: 0\n"
      "occupied_thresh: %.3f\nfree_thresh: %.3f\n",
      image_name, map.resolution, map.origin.x(), map.origin.y(), kMapServerOccupiedThreshold,
      kMapServerFreeThreshold);
}

}  // namespace semap
