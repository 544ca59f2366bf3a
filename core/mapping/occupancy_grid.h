#ifndef SEMAP_CORE_MAPPING_OCCUPANCY_GRID_H_
#define SEMAP_CORE_MAPPING_OCCUPANCY_GRID_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// Integer cell coordinates; cell (i, j) covers [i, i+1) x [j, j+1) times the resolution.
struct CellIndex {
  int32_t x = 0;
  int32_t y = 0;
  bool operator==(const CellIndex&) const = default;
};

// A rectangle of cells, both corners included.
struct CellBounds {
  CellIndex min;
  CellIndex max;
  int32_t width() const { return max.x - min.x + 1; }
  int32_t height() const { return max.y - min.y + 1; }
  // Grows to hold `other` too.
  void Include(const CellBounds& other) {
    min = {std::min(min.x, other.min.x), std::min(min.y, other.min.y)};
    max = {std::max(max.x, other.max.x), std::max(max.y, other.max.y)};
  }
};

enum class CellState : uint8_t { kUnknown, kFree, kOccupied };

// A log-odds occupancy grid (Thrun, Burgard and Fox, Probabilistic Robotics, ch. 9) that
// grows with the explored area: cells live in square tiles created on first touch, so a
// map costs memory only where the robot has looked. Tiles are also the unit of
// persistence; the grid remembers which changed since they were last taken.
class OccupancyGrid {
 public:
  static constexpr int kTileSide = 64;  // cells; 3.2 m at 5 cm
  static constexpr int kTileCells = kTileSide * kTileSide;

  struct Options {
    double resolution_m = 0.05;      // cell side; thesis 3.4.2 uses 5 cm
    float log_odds_hit = 0.847f;     // log(0.7 / 0.3): a return makes a cell 70 % occupied
    float log_odds_miss = -0.405f;   // log(0.4 / 0.6): a beam through it, 40 %
    float log_odds_min = -4.0f;      // clamping keeps the map able to change its mind
    float log_odds_max = 4.0f;
    float occupied_probability = 0.65f;  // above: occupied (ROS map_server default)
    float free_probability = 0.35f;      // below: free (two misses, no hit)
    // How far a beam with no return (range >= range_max) clears the cells it crossed.
    // Off by default: a missing return is not evidence of free space, because black and
    // shiny surfaces swallow beams (thesis 4.4), and clearing along them erases the walls
    // behind such objects and the unknown space beyond.
    double no_return_clear_range_m = 0.0;
    // ... and only where a run of at least this many consecutive beams (centred on it)
    // all return nothing: open space, not the scattered dropouts of a dark or shiny
    // surface (up to 45 % of its beams, thesis 4.4), which would clear through it.
    int no_return_clear_min_run = 5;
    // The static-map rule (thesis 3.4.2): once a cell's log-odds has fallen to this level
    // it has been seen free enough to be locked, and returns no longer raise it, unless
    // one of its 8 neighbours is occupied (so that walls do not shrink or shift with
    // localisation error). NaN, the default of a plain grid, disables locking.
    float free_lock_log_odds = std::numeric_limits<float>::quiet_NaN();
  };

  // Tile coordinates: tile (tx, ty) holds cells [tx*64, tx*64+64) x [ty*64, ty*64+64).
  struct TileKey {
    int32_t tx = 0;
    int32_t ty = 0;
    bool operator==(const TileKey&) const = default;
  };
  struct TileKeyHash {
    std::size_t operator()(const TileKey& k) const {
      return std::hash<uint64_t>()((static_cast<uint64_t>(static_cast<uint32_t>(k.tx)) << 32) |
                                   static_cast<uint32_t>(k.ty));
    }
  };
  // Log-odds of each cell, row-major (y then x); NaN marks a cell never observed.
  using TileCells = std::array<float, kTileCells>;
  // What full insertions saw of each cell of a tile (ReturnShare): the scans with a return
  // in it, then the scans crossing it, in the cells' order, saturating.
  using TileCounts = std::array<uint16_t, 2 * kTileCells>;

  explicit OccupancyGrid(const Options& options);
  OccupancyGrid(const OccupancyGrid&) = delete;
  OccupancyGrid& operator=(const OccupancyGrid&) = delete;
  OccupancyGrid(OccupancyGrid&&) = default;

  const Options& options() const { return options_; }
  double resolution() const { return options_.resolution_m; }

  // How much of what is known a scan may change.
  struct Insertion {
    // Known cells are those already free or occupied. false: the scan's returns and
    // crossings change only the others (new ground, and cells not yet decided), so that a
    // pose off by a few centimetres cannot thicken, shift or wear away what is mapped.
    bool rewrites_known_cells = true;
  };

  // Casts every beam of the scan from the sensor, taken at map_from_robot: cells the beam
  // crossed become more free, the cell of its return more occupied. Each cell is updated
  // at most once per scan and a return wins over a crossing, so that grazing beams do not
  // erode walls.
  void InsertScan(const Pose2& map_from_robot, const LaserScan& scan) { InsertScan(map_from_robot, scan, Insertion{}); }
  void InsertScan(const Pose2& map_from_robot, const LaserScan& scan, const Insertion& insertion);
  // How far along its beam beam i of `scan` changes cells when inserted: its range for a
  // return, the clearing range for a no-return beam in open space, else 0.
  double BeamReach(const LaserScan& scan, std::size_t i) const;

  // NaN if never observed.
  float LogOdds(const CellIndex& cell) const;
  // Of the full insertions (InsertScan without restrictions) that saw the cell since it
  // was created or restored, the share that had a return in it; 0 if none saw it. A thin
  // panel seen edge-on by some scans and face-on by others is locked free by the static
  // map's rule, yet returns in a large share of them: it is structure, where a person's
  // path returns in a few scans out of hundreds.
  double ReturnShare(const CellIndex& cell) const;
  CellState State(const CellIndex& cell) const;
  static float Probability(float log_odds) { return 1.0f - 1.0f / (1.0f + std::exp(log_odds)); }

  CellIndex CellOf(const Eigen::Vector2d& point) const;
  // Map-frame position of a cell's lower-left corner.
  // Inline: taking a tile's free cells (FreeCells) takes each one's centre.
  Eigen::Vector2d CellCorner(const CellIndex& cell) const {
    return {cell.x * options_.resolution_m, cell.y * options_.resolution_m};
  }
  Eigen::Vector2d CellCentre(const CellIndex& cell) const {
    return CellCorner(cell) + Eigen::Vector2d::Constant(0.5 * options_.resolution_m);
  }

  // The log-odds equivalents of occupied_probability and free_probability.
  float occupied_log_odds() const { return occupied_log_odds_; }
  float free_log_odds() const { return free_log_odds_; }
  // Calls visit(cell, log_odds) for every stored cell, NaN (unobserved) ones included,
  // tile by tile: one look-up per 4096 cells instead of one per cell.
  // Tiles come in TileKeys' order, not the hash map's: what is built from the cells (the
  // localiser's free cells, among which it draws random hypotheses) must not depend on the
  // order the tiles were made or loaded in, or a restarted site localises differently.
  template <typename Visit>
  void ForEachStoredCell(Visit&& visit) const {
    for (const TileKey& key : TileKeys()) {
      const Tile& tile = *tiles_.at(key);
      for (int i = 0; i < kTileCells; ++i) {
        visit(CellIndex{key.tx * kTileSide + i % kTileSide, key.ty * kTileSide + i / kTileSide}, tile.log_odds[i]);
      }
    }
  }

  // The same for the stored cells within `bounds` only, tile by tile.
  template <typename Visit>
  void ForEachStoredCellIn(const CellBounds& bounds, Visit&& visit) const {
    const TileKey low = TileKeyOf(bounds.min), high = TileKeyOf(bounds.max);
    for (int32_t ty = low.ty; ty <= high.ty; ++ty) {
      for (int32_t tx = low.tx; tx <= high.tx; ++tx) {
        const TileCells* cells = FindTile({tx, ty});
        if (!cells) continue;
        const int32_t x0 = std::max(bounds.min.x, tx * kTileSide), x1 = std::min(bounds.max.x, tx * kTileSide + kTileSide - 1);
        const int32_t y0 = std::max(bounds.min.y, ty * kTileSide), y1 = std::min(bounds.max.y, ty * kTileSide + kTileSide - 1);
        for (int32_t y = y0; y <= y1; ++y) {
          for (int32_t x = x0; x <= x1; ++x) visit(CellIndex{x, y}, (*cells)[(y - ty * kTileSide) * kTileSide + (x - tx * kTileSide)]);
        }
      }
    }
  }

  // The smallest rectangle holding every observed cell, or nothing if none is (kept up
  // to date as cells are first observed: nothing to compute).
  std::optional<CellBounds> ObservedBounds() const { return observed_bounds_; }
  // The cells of every tile there is: the area the grid holds memory for, a superset of
  // ObservedBounds kept up to date as tiles are made (nothing to compute).
  std::optional<CellBounds> TileExtent() const { return tile_extent_; }
  // The tile-aligned cells that hold `cell`, and that tile's key.
  static CellBounds TileCellsOf(const CellIndex& cell);
  static TileKey TileKeyOf(const CellIndex& cell);
  std::size_t ObservedCellCount() const;
  // Changes whenever a cell becomes or stops being occupied: what a distance field over the
  // occupied cells depends on.
  uint64_t occupied_version() const { return occupied_version_; }
  // The smallest rectangle holding every cell that became or stopped being occupied since
  // occupied_version() was `version`: what a distance field must recompute around. Nothing
  // when nothing changed, or when the grid no longer knows (it keeps the last
  // kOccupancyChangesKept changes, and none across a RestoreTile): then assume everything.
  std::optional<CellBounds> OccupancyChangesSince(uint64_t version) const;
  // The cells that became occupied since occupied_version() was `version`, when nothing
  // else changed (no cell stopped being occupied) and the grid still knows; nothing
  // otherwise. A session localised in the map only adds: distances then only shrink.
  std::optional<std::vector<CellIndex>> OnlyNewlyOccupiedSince(uint64_t version) const;
  static constexpr std::size_t kOccupancyChangesKept = 8192;
  // Changes whenever a cell becomes or stops being free, or a tile is restored: what the
  // free cells depend on (FreeCells). A tile's FreeStamp is the version its free cells
  // last changed at (0 for a tile not there, or whose cells never were free).
  uint64_t free_version() const { return free_version_; }
  uint64_t FreeStamp(const TileKey& key) const;

  // Scans inserted so far, whatever they changed.
  uint32_t scans_inserted() const { return scan_counter_; }

  // Persistence: the tiles there are; one tile's cells (null if absent); the tiles changed
  // since they were last marked clean (the caller clears them only once they are safely
  // stored); restoring a stored tile.
  std::size_t TileCount() const { return tiles_.size(); }
  // What the stored tiles take in memory.
  std::size_t MemoryBytes() const;
  std::vector<TileKey> TileKeys() const;  // ordered by ty, then tx
  const TileCells* FindTile(const TileKey& key) const;
  std::vector<TileKey> DirtyTiles() const;
  void ClearDirtyTiles() {
    dirty_.clear();
    cached_tile_ = nullptr;  // TileFor marks a tile dirty only when it is not the cached one
  }
  void RestoreTile(const TileKey& key, const TileCells& cells);
  // A tile's return counts, to persist with its cells (null for a tile not there), and
  // restoring them into a restored tile (a restart must not forget which free cells are
  // structure: KnownFree would take them for new ground).
  const TileCounts* FindTileCounts(const TileKey& key) const;
  void RestoreTileCounts(const TileKey& key, const TileCounts& counts);

 private:
  struct Tile {
    TileCells log_odds;
    std::array<uint32_t, kTileCells> last_scan{};  // which scan last updated each cell
    // What full insertions saw of each cell (TileCounts, persisted as they are): scans
    // with a return in it at [i], scans crossing it at [kTileCells + i].
    TileCounts counts{};
    uint64_t free_stamp = 0;  // free_version_ when a cell of it last became or stopped being free
  };
  Tile& TileFor(const TileKey& key);
  // Reading cells along a beam: the tile of the last cell read, found once.
  struct ReadCache {
    CellIndex first;  // the tile's lowest cell
    const TileCells* cells = nullptr;
    bool valid = false;
  };
  // Inline: it runs for every cell a beam crosses. Unsigned offsets from the cached
  // tile's first cell: one comparison each tells whether the cell is in it.
  float LogOdds(const CellIndex& cell, ReadCache& cache) const {
    const auto dx = static_cast<uint32_t>(cell.x - cache.first.x), dy = static_cast<uint32_t>(cell.y - cache.first.y);
    if (!cache.valid || dx >= static_cast<uint32_t>(kTileSide) || dy >= static_cast<uint32_t>(kTileSide)) {
      return RefillAndRead(cell, cache);
    }
    return cache.cells ? (*cache.cells)[dy * kTileSide + dx] : std::numeric_limits<float>::quiet_NaN();
  }
  // Finds the cell's tile for the cache, and reads the cell.
  float RefillAndRead(const CellIndex& cell, ReadCache& cache) const;
  CellState StateOf(float log_odds) const;
  // Whether beam i sits in a run of no-return beams long enough to count as open space.
  bool InOpenSpace(const LaserScan& scan, std::size_t i) const;
  void ExtendTileExtent(const TileKey& key);
  bool HasOccupiedNeighbour(const CellIndex& cell) const;
  void IncludeObserved(const CellIndex& cell);
  void RecordOccupancyChange(const CellIndex& cell, bool became_occupied);
  // ObservedBounds measured over every stored cell.
  std::optional<CellBounds> ScanObservedBounds() const;
  // Applies `delta` unless the cell was already updated during the current scan, or is
  // locked free (see free_lock_log_odds). `counted`: the return or crossing counts in
  // the cell's share of returns.
  void Update(const CellIndex& cell, float delta, bool counted);

  const Options options_;
  const float occupied_log_odds_;  // log-odds equivalent of occupied_probability
  const float free_log_odds_;      // ...and of free_probability
  // Tiles are heap-allocated so that pointers to them stay valid as the map grows; the
  // last one touched is cached because consecutive cells of a beam share a tile.
  std::unordered_map<TileKey, std::unique_ptr<Tile>, TileKeyHash> tiles_;
  Tile* cached_tile_ = nullptr;
  TileKey cached_key_;
  std::unordered_set<TileKey, TileKeyHash> dirty_;
  std::optional<CellBounds> tile_extent_;
  uint32_t scan_counter_ = 0;
  uint64_t occupied_version_ = 0;
  uint64_t free_version_ = 0;
  std::optional<CellBounds> observed_bounds_;
  // The latest changes of occupancy, oldest first, each with the version it made.
  struct OccupancyChange {
    uint64_t version = 0;
    CellIndex cell;
    bool became_occupied = false;
  };
  std::vector<OccupancyChange> occupancy_changes_;
  // Whether every change after `version` is in the list, and the first of them.
  bool KnowsChangesSince(uint64_t version) const;
  std::vector<OccupancyChange>::const_iterator FirstChangeAfter(uint64_t version) const;
  uint64_t changes_known_since_ = 0;  // changes after this version are all in the list
};

}  // namespace semap

#endif  // SEMAP_CORE_MAPPING_OCCUPANCY_GRID_H_
