#include "storage/map_tile_repository.h"

#include <bit>
#include <cstring>
#include <functional>
#include <memory>
#include <span>

#include "absl/strings/str_cat.h"

namespace semap::storage {
namespace {

// Tiles are stored as their raw arrays (float32 log-odds, uint16 counts); the file is then
// only portable between little-endian machines, which is every machine semap targets.
static_assert(std::endian::native == std::endian::little, "tile blobs are little-endian");

template <typename Array>
std::span<const uint8_t> BytesOf(const Array& array) {
  return {reinterpret_cast<const uint8_t*>(array.data()), sizeof(Array)};
}

// DATA_LOSS naming the first stored tile of the layer whose blob is not `bytes` long.
absl::Status CheckLayer(Database& db, absl::string_view site_id, absl::string_view layer, std::size_t bytes) {
  absl::StatusOr<Statement> select = db.Prepare(
      "SELECT tile_x, tile_y, length(cells) FROM map_tiles WHERE site_id = ? AND layer = ? AND length(cells) != ? "
      "LIMIT 1");
  if (!select.ok()) return select.status();
  select->Bind(1, site_id).Bind(2, layer).Bind(3, static_cast<int64_t>(bytes));
  absl::StatusOr<bool> row = select->Step();
  if (!row.ok()) return row.status();
  if (!*row) return absl::OkStatus();
  return absl::DataLossError(absl::StrCat("map tile (", select->ColumnInt(0), ", ", select->ColumnInt(1), ") of site '",
                                          site_id, "' has ", select->ColumnInt(2), " bytes of ", layer, "; expected ",
                                          bytes));
}

// Hands every stored tile of one layer of the site to `take`, blob sizes checked before.
absl::Status ReadLayer(Database& db, absl::string_view site_id, absl::string_view layer,
                       const std::function<void(const OccupancyGrid::TileKey&, std::span<const uint8_t>)>& take) {
  absl::StatusOr<Statement> select =
      db.Prepare("SELECT tile_x, tile_y, cells FROM map_tiles WHERE site_id = ? AND layer = ?");
  if (!select.ok()) return select.status();
  select->Bind(1, site_id).Bind(2, layer);
  for (;;) {
    absl::StatusOr<bool> row = select->Step();
    if (!row.ok()) return row.status();
    if (!*row) return absl::OkStatus();
    take({static_cast<int32_t>(select->ColumnInt(0)), static_cast<int32_t>(select->ColumnInt(1))},
         select->ColumnBlob(2));
  }
}

}  // namespace

absl::Status MapTileRepository::SaveTiles(absl::string_view site_id, const OccupancyGrid& grid,
                                          const std::vector<OccupancyGrid::TileKey>& keys,
                                          double now) {
  return db_.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> upsert = db_.Prepare(
        "INSERT OR REPLACE INTO map_tiles (site_id, layer, tile_x, tile_y, cells, updated_at) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    if (!upsert.ok()) return upsert.status();
    auto write = [&](const OccupancyGrid::TileKey& key, absl::string_view layer, std::span<const uint8_t> blob) {
      return upsert->Reset()
          .Bind(1, site_id)
          .Bind(2, layer)
          .Bind(3, static_cast<int64_t>(key.tx))
          .Bind(4, static_cast<int64_t>(key.ty))
          .BindBlob(5, blob)
          .Bind(6, now)
          .Run();
    };
    for (const OccupancyGrid::TileKey& key : keys) {
      const OccupancyGrid::TileCells* tile = grid.FindTile(key);
      if (!tile) continue;
      if (absl::Status written = write(key, kOccupancyLayer, BytesOf(*tile)); !written.ok()) return written;
      const OccupancyGrid::TileCounts* counts = grid.FindTileCounts(key);
      if (absl::Status written = write(key, kReturnCountsLayer, BytesOf(*counts)); !written.ok()) return written;
    }
    return absl::OkStatus();
  });
}

absl::Status MapTileRepository::LoadTiles(absl::string_view site_id, OccupancyGrid& grid) {
  // Both layers are checked before the grid is touched, and read in one transaction; each
  // tile goes straight into the grid (no copy of the whole map is held on the way).
  return db_.ReadTransaction([&]() -> absl::Status {
    if (absl::Status s = CheckLayer(db_, site_id, kOccupancyLayer, sizeof(OccupancyGrid::TileCells)); !s.ok()) return s;
    if (absl::Status s = CheckLayer(db_, site_id, kReturnCountsLayer, sizeof(OccupancyGrid::TileCounts)); !s.ok()) {
      return s;
    }
    auto cells = std::make_unique<OccupancyGrid::TileCells>();
    absl::Status read = ReadLayer(db_, site_id, kOccupancyLayer,
                                  [&](const OccupancyGrid::TileKey& key, std::span<const uint8_t> blob) {
                                    std::memcpy(cells->data(), blob.data(), blob.size());
                                    grid.RestoreTile(key, *cells);
                                  });
    if (!read.ok()) return read;
    // Files from before the counts were kept have none: their tiles start from no counts.
    auto counts = std::make_unique<OccupancyGrid::TileCounts>();
    return ReadLayer(db_, site_id, kReturnCountsLayer,
                     [&](const OccupancyGrid::TileKey& key, std::span<const uint8_t> blob) {
                       std::memcpy(counts->data(), blob.data(), blob.size());
                       grid.RestoreTileCounts(key, *counts);
                     });
  });
}

}  // namespace semap::storage
