#ifndef SEMAP_CORE_MAPPING_MAP_RENDER_H_
#define SEMAP_CORE_MAPPING_MAP_RENDER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/mapping/occupancy_grid.h"

namespace semap {

// The observed part of a grid as a dense raster, row 0 at the lowest y, in the
// nav_msgs/OccupancyGrid convention: -1 unknown, else occupancy probability in percent.
struct RasterMap {
  int32_t width = 0;
  int32_t height = 0;
  double resolution = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // lower-left corner of cell (0, 0)
  std::vector<int8_t> cells;
  // The trinary shade of each cell as map_server reads it (0 occupied, 254 free,
  // 205 unknown), same layout as cells.
  std::vector<uint8_t> shades;
};

// The observed cells' bounding rectangle, cut to `window` if given. Nothing if no cell
// (in the window) has been observed.
std::optional<CellBounds> RasterBounds(const OccupancyGrid& grid, const std::optional<CellBounds>& window = {});
// The grid over those bounds (RasterBounds); nothing if there are none.
std::optional<RasterMap> Rasterise(const OccupancyGrid& grid, const std::optional<CellBounds>& window = {});
// The grid over exactly these cells (e.g. bounds RasterBounds gave).
RasterMap RasteriseCells(const OccupancyGrid& grid, const CellBounds& bounds);

// Image encodings, row 0 at the top (highest y) as image viewers and map_server expect.
absl::StatusOr<std::vector<uint8_t>> EncodePgm(const RasterMap& map);
absl::StatusOr<std::vector<uint8_t>> EncodePng(const RasterMap& map);
// A thing to draw on the map: a dot at a map-frame position, with a caption.
struct MapMark {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::string caption;
  bool highlighted = false;  // drawn in a second colour (e.g. named objects)
  bool raised = false;       // it stands on a surface (a table): a square, not a dot
};
// How much larger than the map a marked PNG is drawn, so that captions stay readable.
inline constexpr int kMarkedMapScale = 2;
// The map as a colour PNG with the marks drawn on it, scaled up `scale` times.
absl::StatusOr<std::vector<uint8_t>> EncodeMarkedPng(const RasterMap& map, const std::vector<MapMark>& marks,
                                                     int scale = kMarkedMapScale);
// The map_server YAML that goes with the PGM; `image_name` is the file it points at.
std::string MapServerYaml(const RasterMap& map, const std::string& image_name);

// The ROS map_server reading thresholds written into the YAML. The unknown shade 205
// reads as p = 0.196, which these make neither free nor occupied.
inline constexpr double kMapServerOccupiedThreshold = 0.65;
inline constexpr double kMapServerFreeThreshold = 0.196;

}  // namespace semap

#endif  // SEMAP_CORE_MAPPING_MAP_RENDER_H_
