// Cost of storing the tiles one scan dirtied, in one transaction, on a real file in WAL
// mode with full synchronous commits (what the server does every flush).

#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "robot-agent/sim/room_scenario.h"
#include "storage/map_tile_repository.h"
#include "storage/site_repository.h"

namespace semap::storage {
namespace {

void BM_SaveDirtyTiles(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("semap-bench-" + std::to_string(getpid()) + ".db")).string();
  {
    auto db = Database::Open(path);
    if (!db.ok()) {
      state.SkipWithError(std::string(db.status().message()).c_str());
      return;
    }
    SiteRepository(**db).Create({"bench", "", 0.05, 0}).IgnoreError();
    MapTileRepository tiles(**db);
    sim::RoomScenario room;
    room.width_m = room.height_m = static_cast<double>(state.range(0));
    room.frames = 32;
    const std::vector<SensorFrame> frames = sim::RoomFrames(room, "bench", "s");
    OccupancyGrid grid(OccupancyGrid::Options{});
    std::size_t i = 0, tiles_written = 0;
    for (auto _ : state) {
      const SensorFrame& f = frames[i++ % frames.size()];
      state.PauseTiming();
      grid.InsertScan(f.odometry, *f.scan);
      const auto dirty = grid.DirtyTiles();
      state.ResumeTiming();
      if (!tiles.SaveTiles("bench", grid, dirty, 0.0).ok()) state.SkipWithError("save failed");
      grid.ClearDirtyTiles();
      tiles_written += dirty.size();
    }
    state.counters["tiles_per_flush"] = static_cast<double>(tiles_written) / state.iterations();
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}
BENCHMARK(BM_SaveDirtyTiles)->Arg(6)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semap::storage
