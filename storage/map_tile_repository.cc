#include "storage/map_tile_repository.h"

#include <bit>
#include <cstring>
#include <functional>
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

// Every stored tile of one layer of the site, each checked to be `bytes` long (DATA_LOSS
// naming the tile and layer otherwise), handed to `take`.
absl::Status ReadLayer(Database& db, absl::string_view site_id, absl::string_view layer, std::size_t bytes,
                       const std::function<void(const OccupancyGrid::TileKey&, std::span<const uint8_t>)>& take) {
  return db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> select =
        db.Prepare("SELECT tile_x, tile_y, cells FROM map_tiles WHERE site_id = ? AND layer = ?");
    if (!select.ok()) return select.status();
    select->Bind(1, site_id).Bind(2, layer);
    for (;;) {
      absl::StatusOr<bool> row = select->Step();
      if (!row.ok()) return row.status();
      if (!*row) return absl::OkStatus();
      const OccupancyGrid::TileKey key{static_cast<int32_t>(select->ColumnInt(0)),
                                       static_cast<int32_t>(select->ColumnInt(1))};
      std::span<const uint8_t> blob = select->ColumnBlob(2);
      if (blob.size() != bytes) {
        return absl::DataLossError(absl::StrCat("map tile (", key.tx, ", ", key.ty, ") of site '", site_id,
                                                "' has ", blob.size(), " bytes of ", layer, "; expected ", bytes));
      }
      take(key, blob);
    }
  });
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
      const std::optional<OccupancyGrid::TileCounts> counts = grid.FindTileCounts(key);
      if (absl::Status written = write(key, kReturnCountsLayer, BytesOf(*counts)); !written.ok()) return written;
    }
    return absl::OkStatus();
  });
}

absl::Status MapTileRepository::LoadTiles(absl::string_view site_id, OccupancyGrid& grid) {
  std::vector<std::pair<OccupancyGrid::TileKey, OccupancyGrid::TileCells>> cells;
  std::vector<std::pair<OccupancyGrid::TileKey, OccupancyGrid::TileCounts>> counts;
  absl::Status read = ReadLayer(db_, site_id, kOccupancyLayer, sizeof(OccupancyGrid::TileCells),
                                [&](const OccupancyGrid::TileKey& key, std::span<const uint8_t> blob) {
                                  auto& [k, tile] = cells.emplace_back();
                                  k = key;
                                  std::memcpy(tile.data(), blob.data(), blob.size());
                                });
  if (!read.ok()) return read;
  // Files from before the counts were kept have none: their tiles start from no counts.
  read = ReadLayer(db_, site_id, kReturnCountsLayer, sizeof(OccupancyGrid::TileCounts),
                   [&](const OccupancyGrid::TileKey& key, std::span<const uint8_t> blob) {
                     auto& [k, tile] = counts.emplace_back();
                     k = key;
                     std::memcpy(tile.data(), blob.data(), blob.size());
                   });
  if (!read.ok()) return read;
  for (const auto& [key, tile] : cells) grid.RestoreTile(key, tile);
  for (const auto& [key, tile] : counts) grid.RestoreTileCounts(key, tile);
  return absl::OkStatus();
}

}  // namespace semap::storage
