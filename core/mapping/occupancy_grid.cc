#include "core/mapping/occupancy_grid.h"

#include <algorithm>
#include <limits>
#include <tuple>

#include "core/sensors/beam_directions.h"

namespace semap {
namespace {

constexpr float kUnobserved = std::numeric_limits<float>::quiet_NaN();

int32_t FloorDiv(int32_t a, int32_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

OccupancyGrid::TileKey TileOf(const CellIndex& c) {
  return {FloorDiv(c.x, OccupancyGrid::kTileSide), FloorDiv(c.y, OccupancyGrid::kTileSide)};
}

int OffsetInTile(const CellIndex& c, const OccupancyGrid::TileKey& t) {
  return (c.y - t.ty * OccupancyGrid::kTileSide) * OccupancyGrid::kTileSide +
         (c.x - t.tx * OccupancyGrid::kTileSide);
}

// Visits the cells a segment crosses, in order, from the cell of `from` up to but not
// including the cell of `to` (Amanatides and Woo's traversal, exact for any direction).
template <typename Visit>
void TraverseCells(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double resolution,
                   Visit&& visit) {
  const Eigen::Vector2d a = from / resolution, b = to / resolution;
  CellIndex cell{static_cast<int32_t>(std::floor(a.x())), static_cast<int32_t>(std::floor(a.y()))};
  const CellIndex last{static_cast<int32_t>(std::floor(b.x())),
                       static_cast<int32_t>(std::floor(b.y()))};
  const Eigen::Vector2d d = b - a;
  const int step_x = d.x() > 0 ? 1 : -1, step_y = d.y() > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double delta_x = d.x() != 0 ? std::abs(1.0 / d.x()) : kInf;
  const double delta_y = d.y() != 0 ? std::abs(1.0 / d.y()) : kInf;
  double t_x = d.x() != 0 ? ((step_x > 0 ? cell.x + 1 - a.x() : a.x() - cell.x) * delta_x) : kInf;
  double t_y = d.y() != 0 ? ((step_y > 0 ? cell.y + 1 - a.y() : a.y() - cell.y) * delta_y) : kInf;
  // The number of cells crossed is bounded by the Manhattan distance between end cells.
  int remaining = std::abs(last.x - cell.x) + std::abs(last.y - cell.y);
  while (remaining-- > 0 && !(cell == last)) {
    visit(cell);
    if (t_x < t_y) {
      cell.x += step_x;
      t_x += delta_x;
    } else {
      cell.y += step_y;
      t_y += delta_y;
    }
  }
}

}  // namespace

OccupancyGrid::OccupancyGrid(const Options& options)
    : options_(options),
      occupied_log_odds_(std::log(options.occupied_probability / (1.0f - options.occupied_probability))),
      free_log_odds_(std::log(options.free_probability / (1.0f - options.free_probability))) {}

OccupancyGrid::Tile& OccupancyGrid::TileFor(const TileKey& key) {
  if (cached_tile_ && cached_key_ == key) return *cached_tile_;
  std::unique_ptr<Tile>& tile = tiles_[key];
  if (!tile) {
    tile = std::make_unique<Tile>();
    tile->log_odds.fill(kUnobserved);
    ExtendTileExtent(key);
  }
  dirty_.insert(key);  // every caller is about to write
  cached_tile_ = tile.get();
  cached_key_ = key;
  return *tile;
}

float OccupancyGrid::RefillAndRead(const CellIndex& cell, ReadCache& cache) const {
  const TileKey key = TileOf(cell);
  cache.first = {key.tx * kTileSide, key.ty * kTileSide};
  cache.cells = FindTile(key);
  cache.valid = true;
  return cache.cells ? (*cache.cells)[OffsetInTile(cell, key)] : kUnobserved;
}

CellState OccupancyGrid::StateOf(float log_odds) const {
  // The log-odds equivalents of the probability thresholds: no exp a cell. NaN compares
  // false both ways, so an unobserved cell is unknown.
  if (log_odds > occupied_log_odds_) return CellState::kOccupied;
  if (log_odds < free_log_odds_) return CellState::kFree;
  return CellState::kUnknown;
}

bool OccupancyGrid::HasOccupiedNeighbour(const CellIndex& cell) const {
  ReadCache cache;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx || dy) && StateOf(LogOdds({cell.x + dx, cell.y + dy}, cache)) == CellState::kOccupied) return true;
    }
  }
  return false;
}

void OccupancyGrid::Update(const CellIndex& cell, float delta, bool counted) {
  const TileKey key = TileOf(cell);
  Tile& tile = TileFor(key);
  const int offset = OffsetInTile(cell, key);
  if (tile.last_scan[offset] == scan_counter_) return;
  tile.last_scan[offset] = scan_counter_;
  if (counted) {
    uint16_t& count = tile.counts[delta > 0 ? offset : kTileCells + offset];
    if (count < UINT16_MAX) ++count;
  }
  float& value = tile.log_odds[offset];
  const bool first_observation = std::isnan(value);
  const float before = first_observation ? 0.0f : value;
  // Locked free (thesis 3.4.2); the neighbour test comes last because it costs 8 look-ups.
  if (delta > 0 && before <= options_.free_lock_log_odds && !HasOccupiedNeighbour(cell)) return;
  const float occupied_above = occupied_log_odds_;
  value = std::clamp(before + delta, options_.log_odds_min, options_.log_odds_max);
  if (first_observation) IncludeObserved(cell);
  if ((before > occupied_above) != (value > occupied_above)) RecordOccupancyChange(cell, value > occupied_above);
  if ((before < free_log_odds_) != (value < free_log_odds_)) tile.free_stamp = ++free_version_;
}

void OccupancyGrid::IncludeObserved(const CellIndex& cell) {
  if (observed_bounds_) {
    observed_bounds_->Include({cell, cell});
  } else {
    observed_bounds_ = CellBounds{cell, cell};
  }
}

void OccupancyGrid::RecordOccupancyChange(const CellIndex& cell, bool became_occupied) {
  ++occupied_version_;
  if (occupancy_changes_.size() >= kOccupancyChangesKept) {
    // The older half goes: a reader further behind than that recomputes everything.
    const auto dropped = occupancy_changes_.begin() + static_cast<std::ptrdiff_t>(kOccupancyChangesKept / 2);
    changes_known_since_ = (dropped - 1)->version;
    occupancy_changes_.erase(occupancy_changes_.begin(), dropped);
  }
  occupancy_changes_.push_back({occupied_version_, cell, became_occupied});
}

std::vector<OccupancyGrid::OccupancyChange>::const_iterator OccupancyGrid::FirstChangeAfter(uint64_t version) const {
  // Changes are in version order.
  return std::upper_bound(occupancy_changes_.begin(), occupancy_changes_.end(), version,
                          [](uint64_t v, const OccupancyChange& c) { return v < c.version; });
}

bool OccupancyGrid::KnowsChangesSince(uint64_t version) const {
  return version >= changes_known_since_ && version < occupied_version_;
}

std::optional<CellBounds> OccupancyGrid::OccupancyChangesSince(uint64_t version) const {
  if (!KnowsChangesSince(version)) return std::nullopt;
  const auto first = FirstChangeAfter(version);
  if (first == occupancy_changes_.end()) return std::nullopt;
  CellBounds bounds{first->cell, first->cell};
  for (auto it = first; it != occupancy_changes_.end(); ++it) bounds.Include({it->cell, it->cell});
  return bounds;
}

std::optional<std::vector<CellIndex>> OccupancyGrid::OnlyNewlyOccupiedSince(uint64_t version) const {
  if (!KnowsChangesSince(version)) return std::nullopt;
  std::vector<CellIndex> cells;
  for (auto it = FirstChangeAfter(version); it != occupancy_changes_.end(); ++it) {
    if (!it->became_occupied) return std::nullopt;
    cells.push_back(it->cell);
  }
  if (cells.empty()) return std::nullopt;
  return cells;
}

bool OccupancyGrid::InOpenSpace(const LaserScan& scan, std::size_t i) const {
  const int half_run = options_.no_return_clear_min_run / 2;
  for (int k = -half_run; k <= half_run; ++k) {
    const long j = static_cast<long>(i) + k;
    if (j < 0 || j >= static_cast<long>(scan.ranges.size())) return false;
    if (scan.ranges[static_cast<std::size_t>(j)] < scan.range_max) return false;
  }
  return true;
}

double OccupancyGrid::BeamReach(const LaserScan& scan, std::size_t i) const {
  const float r = scan.ranges[i];
  if (r < scan.range_min) return 0.0;  // invalid reading: says nothing
  if (scan.IsReturn(r)) return r;
  if (!InOpenSpace(scan, i)) return 0.0;
  return std::min<double>(scan.range_max, options_.no_return_clear_range_m);
}

void OccupancyGrid::InsertScan(const Pose2& map_from_robot, const LaserScan& scan, const Insertion& insertion) {
  const bool full = insertion.rewrites_known_cells;
  ++scan_counter_;  // stamps start at 0, so the first scan is 1
  const Pose2 map_from_sensor = map_from_robot * scan.sensor_pose;
  const Eigen::Vector2d origin = map_from_sensor.translation();
  // Consecutive cells of a beam mostly share a tile. A tile this scan creates is missing
  // from the cache until it moves on, but every cell of it that is not still unobserved
  // was updated by this scan, and Update leaves such a cell alone whatever is read.
  ReadCache cache;
  const BeamDirections& directions = DirectionsOf(scan);
  auto unknown = [&](const CellIndex& cell) { return StateOf(LogOdds(cell, cache)) == CellState::kUnknown; };

  // Returns first: a cell holding any return this scan is marked occupied, however many
  // other beams pass through it.
  std::vector<Eigen::Vector2d> ends;
  std::vector<bool> is_return;
  ends.reserve(scan.ranges.size());
  is_return.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const bool hit = scan.IsReturn(scan.ranges[i]);
    const double reach = BeamReach(scan, i);
    if (!hit && reach <= 0.0) continue;
    const Eigen::Vector2d end = map_from_sensor * Eigen::Vector2d(reach * directions.cos[i], reach * directions.sin[i]);
    // A return on a known cell that the insertion may not change is left alone, unmarked:
    // no crossing beam of this scan changes a known cell either, and a mark would have its
    // tile stored again for nothing.
    if (hit && (full || unknown(CellOf(end)))) Update(CellOf(end), options_.log_odds_hit, full);
    ends.push_back(end);
    is_return.push_back(hit);
  }
  for (std::size_t i = 0; i < ends.size(); ++i) {
    auto cross = [&](const CellIndex& cell) {
      if (full || unknown(cell)) {
        Update(cell, options_.log_odds_miss, full);
      }
    };
    TraverseCells(origin, ends[i], options_.resolution_m, cross);
    // A no-return beam also clears the cell it stops in.
    if (!is_return[i]) cross(CellOf(ends[i]));
  }
}

float OccupancyGrid::LogOdds(const CellIndex& cell) const {
  const TileKey key = TileOf(cell);
  const TileCells* tile = FindTile(key);
  return tile ? (*tile)[OffsetInTile(cell, key)] : kUnobserved;
}

double OccupancyGrid::ReturnShare(const CellIndex& cell) const {
  const TileKey key = TileOf(cell);
  auto it = tiles_.find(key);
  if (it == tiles_.end()) return 0.0;
  const int offset = OffsetInTile(cell, key);
  const TileCounts& counts = it->second->counts;
  const double returns = counts[offset], seen = returns + counts[kTileCells + offset];
  return seen > 0 ? returns / seen : 0.0;
}

CellState OccupancyGrid::State(const CellIndex& cell) const { return StateOf(LogOdds(cell)); }

CellIndex OccupancyGrid::CellOf(const Eigen::Vector2d& point) const {
  return {static_cast<int32_t>(std::floor(point.x() / options_.resolution_m)),
          static_cast<int32_t>(std::floor(point.y() / options_.resolution_m))};
}

OccupancyGrid::TileKey OccupancyGrid::TileKeyOf(const CellIndex& cell) { return TileOf(cell); }

CellBounds OccupancyGrid::TileCellsOf(const CellIndex& cell) {
  const CellIndex first{FloorDiv(cell.x, kTileSide) * kTileSide, FloorDiv(cell.y, kTileSide) * kTileSide};
  return {first, {first.x + kTileSide - 1, first.y + kTileSide - 1}};
}

void OccupancyGrid::ExtendTileExtent(const TileKey& key) {
  const CellBounds tile = TileCellsOf({key.tx * kTileSide, key.ty * kTileSide});
  if (tile_extent_) {
    tile_extent_->Include(tile);
  } else {
    tile_extent_ = tile;
  }
}

std::optional<CellBounds> OccupancyGrid::ScanObservedBounds() const {
  std::optional<CellBounds> bounds;
  for (const auto& [key, tile] : tiles_) {
    for (int i = 0; i < kTileCells; ++i) {
      if (std::isnan(tile->log_odds[i])) continue;
      const CellIndex c{key.tx * kTileSide + i % kTileSide, key.ty * kTileSide + i / kTileSide};
      if (bounds) {
        bounds->Include({c, c});
      } else {
        bounds = CellBounds{c, c};
      }
    }
  }
  return bounds;
}

std::size_t OccupancyGrid::ObservedCellCount() const {
  std::size_t count = 0;
  for (const auto& [key, tile] : tiles_) {
    count += std::count_if(tile->log_odds.begin(), tile->log_odds.end(),
                           [](float l) { return !std::isnan(l); });
  }
  return count;
}

std::vector<OccupancyGrid::TileKey> OccupancyGrid::DirtyTiles() const {
  return {dirty_.begin(), dirty_.end()};
}

std::vector<OccupancyGrid::TileKey> OccupancyGrid::TileKeys() const {
  std::vector<TileKey> keys;
  keys.reserve(tiles_.size());
  for (const auto& [key, tile] : tiles_) keys.push_back(key);
  std::sort(keys.begin(), keys.end(),
            [](const TileKey& a, const TileKey& b) { return std::tie(a.ty, a.tx) < std::tie(b.ty, b.tx); });
  return keys;
}

const OccupancyGrid::TileCells* OccupancyGrid::FindTile(const TileKey& key) const {
  auto it = tiles_.find(key);
  return it == tiles_.end() ? nullptr : &it->second->log_odds;
}

void OccupancyGrid::RestoreTile(const TileKey& key, const TileCells& cells) {
  std::unique_ptr<Tile>& tile = tiles_[key];
  const bool replaced = tile != nullptr;
  if (!tile) {
    tile = std::make_unique<Tile>();
    ExtendTileExtent(key);
  }
  tile->log_odds = cells;
  tile->free_stamp = ++free_version_;
  // A replaced tile may have held the only observed cells at an edge: measured again.
  // A new one only adds its own.
  if (replaced) {
    observed_bounds_ = ScanObservedBounds();
  } else {
    for (int i = 0; i < kTileCells; ++i) {
      if (!std::isnan(cells[i])) IncludeObserved({key.tx * kTileSide + i % kTileSide, key.ty * kTileSide + i / kTileSide});
    }
  }
  // Which cells changed occupancy is not worked out: readers recompute everything.
  ++occupied_version_;
  changes_known_since_ = occupied_version_;
  occupancy_changes_.clear();
}

const OccupancyGrid::TileCounts* OccupancyGrid::FindTileCounts(const TileKey& key) const {
  auto it = tiles_.find(key);
  return it == tiles_.end() ? nullptr : &it->second->counts;
}

void OccupancyGrid::RestoreTileCounts(const TileKey& key, const TileCounts& counts) {
  auto it = tiles_.find(key);
  if (it == tiles_.end()) return;  // counts of a tile whose cells were not stored
  it->second->counts = counts;
}

uint64_t OccupancyGrid::FreeStamp(const TileKey& key) const {
  auto it = tiles_.find(key);
  return it == tiles_.end() ? 0 : it->second->free_stamp;
}

std::size_t OccupancyGrid::MemoryBytes() const { return tiles_.size() * sizeof(Tile); }

}  // namespace semap
