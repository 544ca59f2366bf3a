// Cost of folding one 1081-beam Hokuyo-like scan into the occupancy grid, and of turning
// the grid into an exportable raster.

#include <benchmark/benchmark.h>

#include "core/mapping/map_render.h"
#include "core/mapping/occupancy_grid.h"
#include "robot-agent/sim/room_scenario.h"

namespace semap {
namespace {

std::vector<SensorFrame> Room(double side_m) {
  sim::RoomScenario room;
  room.width_m = room.height_m = side_m;
  room.frames = 64;
  return sim::RoomFrames(room, "bench", "s");
}

// range(0): room side in metres; beams are longer, and cross more cells, in a larger room.
void BM_InsertScan(benchmark::State& state) {
  const std::vector<SensorFrame> frames = Room(static_cast<double>(state.range(0)));
  OccupancyGrid grid(OccupancyGrid::Options{});
  std::size_t i = 0;
  for (auto _ : state) {
    const SensorFrame& f = frames[i++ % frames.size()];
    grid.InsertScan(f.odometry, *f.scan);
  }
  state.SetItemsProcessed(state.iterations() * 1081);
  state.SetLabel("items = beams");
}
BENCHMARK(BM_InsertScan)->Arg(6)->Arg(20)->Unit(benchmark::kMicrosecond);

// A localised session's insertion (known cells are not rewritten) into a room already
// mapped: nearly every cell its beams cross is known, so this is the cost of reading them.
void BM_InsertLocalisedScan(benchmark::State& state) {
  const std::vector<SensorFrame> frames = Room(static_cast<double>(state.range(0)));
  OccupancyGrid grid(OccupancyGrid::Options{});
  for (const SensorFrame& f : frames) grid.InsertScan(f.odometry, *f.scan);
  OccupancyGrid::Insertion localised;
  localised.rewrites_known_cells = false;
  std::size_t i = 0;
  for (auto _ : state) {
    const SensorFrame& f = frames[i++ % frames.size()];
    grid.InsertScan(f.odometry, *f.scan, localised);
  }
  state.SetItemsProcessed(state.iterations() * 1081);
  state.SetLabel("items = beams");
}
BENCHMARK(BM_InsertLocalisedScan)->Arg(6)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_Rasterise(benchmark::State& state) {
  OccupancyGrid grid(OccupancyGrid::Options{});
  for (const SensorFrame& f : Room(static_cast<double>(state.range(0)))) grid.InsertScan(f.odometry, *f.scan);
  for (auto _ : state) benchmark::DoNotOptimize(Rasterise(grid));
}
BENCHMARK(BM_Rasterise)->Arg(6)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace semap
