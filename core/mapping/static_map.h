#ifndef SEMAP_CORE_MAPPING_STATIC_MAP_H_
#define SEMAP_CORE_MAPPING_STATIC_MAP_H_

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/mapping/occupancy_grid.h"

namespace semap {

// The static map of thesis 3.4.2 (Figure 3.8): an occupancy grid that keeps only what
// never moves. Occupied means always seen occupied; a cell seen free enough is locked free
// and never turns occupied again, except next to an occupied cell (walls must not shrink
// with localisation error); unknown otherwise. It grows as the site is explored.
class StaticMap {
 public:
  struct Options {
    double resolution_m = 0.05;       // thesis 3.4.2
    // The freeness level at which a cell locks: about five misses without a hit
    // (p = 0.12). The thesis gives no number.
    float free_lock_log_odds = -2.0f;
    // Beams with no return clear up to here. The static map must forget people who walked
    // where the scanner sees nothing behind them (the leg-tracker log: two thirds of its
    // beams return nothing within 5.6 m); dropouts on dark objects then clear a little
    // beyond them too, which hits on the same cells outweigh.
    double no_return_clear_range_m = 6.0;
    // A site's map spans at most this much along x and along y, counted in whole tiles.
    // It bounds the memory a client can make the server spend (the map, its distance
    // field, a rendered image): a first frame at (0, 0) and a second at (200 km, 0) are
    // a client's bug, not a building. 500 m holds any building we know of; its distance
    // field then needs up to 1.3 GB while it is computed.
    double max_side_m = 500.0;
    // Beams are mapped up to here; a longer one reads as no return. The longest indoor
    // lasers (SICK LMS) reach 80 m, and one absurd beam would cross thousands of tiles.
    double mapping_range_m = 100.0;
    // Everything else as a plain grid (hit and miss log-odds, clamps, thresholds).
    OccupancyGrid::Options grid;
  };

  explicit StaticMap(const Options& options) : options_(options), grid_(GridOptions(options)) {}
  StaticMap(const StaticMap&) = delete;
  StaticMap& operator=(const StaticMap&) = delete;

  // OUT_OF_RANGE when inserting the scan would make the map span more than max_side_m;
  // the message names `pose_field` (what put the robot there) or the beam that reaches
  // out. Both insertions refuse such scans.
  absl::Status CheckExtent(const Pose2& map_from_robot, const LaserScan& scan, absl::string_view pose_field) const;

  // A scan of the session that defines the map: everything it sees counts.
  void InsertScan(const Pose2& map_from_robot, const LaserScan& scan);
  // A scan of a session placed by the localiser. Its pose errors must not feed back into
  // the map it is localised in (a wall thickened, or its face worn away by grazing beams,
  // by a few centimetres pulls the next placement as far, and so on): it only extends the
  // map into ground not yet known (cells neither free nor occupied). What the map already knows stays as the session that
  // defined it saw it, so a thing that stood there then and has gone since is kept as
  // structure (semap-eval localisation measured both: clearing where beams passed 0.3 m
  // beyond a cell still wore walls down enough to cost 2 % of frames in the house).
  void InsertLocalisedScan(const Pose2& map_from_robot, const LaserScan& scan);
  CellState State(const CellIndex& cell) const { return grid_.State(cell); }
  // A cell is locked when it is free beyond the lock level.
  bool IsLockedFree(const CellIndex& cell) const;

  const OccupancyGrid& grid() const { return grid_; }
  OccupancyGrid& mutable_grid() { return grid_; }

  static OccupancyGrid::Options GridOptions(const Options& options);

 private:
  // The scan as it is mapped: beams beyond mapping_range_m read as no return.
  LaserScan WithinMappingRange(const LaserScan& scan) const;

  Options options_;
  OccupancyGrid grid_;
};

}  // namespace semap

#endif  // SEMAP_CORE_MAPPING_STATIC_MAP_H_
