#include "storage/map_tile_repository.h"

#include <bit>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace semap::storage {

// Tiles are stored as the raw float32 array; the file is then only portable between
// little-endian machines, which is every machine semap targets.
static_assert(std::endian::native == std::endian::little, "tile blobs are little-endian float32");

absl::Status MapTileRepository::SaveTiles(absl::string_view site_id, const OccupancyGrid& grid,
                                          const std::vector<OccupancyGrid::TileKey>& keys,
                                          double now) {
  return db_.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> upsert = db_.Prepare(
        "INSERT OR REPLACE INTO map_tiles (site_id, layer, tile_x, tile_y, cells, updated_at) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    if (!upsert.ok()) return upsert.status();
    for (const OccupancyGrid::TileKey& key : keys) {
      const OccupancyGrid::TileCells* tile = grid.FindTile(key);
      if (!tile) continue;
      const auto* bytes = reinterpret_cast<const uint8_t*>(tile->data());
      absl::Status written = upsert->Reset()
                                 .Bind(1, site_id)
                                 .Bind(2, kOccupancyLayer)
                                 .Bind(3, static_cast<int64_t>(key.tx))
                                 .Bind(4, static_cast<int64_t>(key.ty))
                                 .BindBlob(5, {bytes, sizeof(OccupancyGrid::TileCells)})
                                 .Bind(6, now)
                                 .Run();
      if (!written.ok()) return written;
    }
    return absl::OkStatus();
  });
}

absl::Status MapTileRepository::LoadTiles(absl::string_view site_id, OccupancyGrid& grid) {
  std::vector<std::pair<OccupancyGrid::TileKey, OccupancyGrid::TileCells>> loaded;
  absl::Status status = db_.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> select = db_.Prepare(
        "SELECT tile_x, tile_y, cells FROM map_tiles WHERE site_id = ? AND layer = ?");
    if (!select.ok()) return select.status();
    select->Bind(1, site_id).Bind(2, kOccupancyLayer);
    for (;;) {
      absl::StatusOr<bool> row = select->Step();
      if (!row.ok()) return row.status();
      if (!*row) return absl::OkStatus();
      const OccupancyGrid::TileKey key{static_cast<int32_t>(select->ColumnInt(0)),
                                       static_cast<int32_t>(select->ColumnInt(1))};
      std::span<const uint8_t> blob = select->ColumnBlob(2);
      if (blob.size() != sizeof(OccupancyGrid::TileCells)) {
        return absl::DataLossError(absl::StrCat("map tile (", key.tx, ", ", key.ty, ") of site '",
                                                site_id, "' has ", blob.size(), " bytes; expected ",
                                                sizeof(OccupancyGrid::TileCells)));
      }
      auto& [k, cells] = loaded.emplace_back();
      k = key;
      std::memcpy(cells.data(), blob.data(), blob.size());
    }
  });
  if (!status.ok()) return status;
  for (const auto& [key, cells] : loaded) grid.RestoreTile(key, cells);
  return absl::OkStatus();
}

}  // namespace semap::storage
