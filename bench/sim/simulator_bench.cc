// The simulator must never be the bottleneck: laser scans per second and RGB-D frames
// per second in the house, as a robot touring it sees them.

#include <benchmark/benchmark.h>

#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/sensors.h"

namespace semap::sim {
namespace {

struct HouseTour {
  World world = *LoadWorld("house");
  std::vector<TimedPose> tour = FollowWaypoints(world.dock, world.tour, MotionLimits{});
};

void BM_LaserScan(benchmark::State& state) {
  static const HouseTour house;
  std::mt19937_64 rng(1);
  std::vector<int32_t> ids;
  std::size_t i = 0;
  for (auto _ : state) {
    const TimedPose& p = house.tour[(i += 37) % house.tour.size()];
    const Scene scene(house.world, p.time);
    benchmark::DoNotOptimize(SimulateLaser(scene, p.pose, LaserModel{}, rng, &ids));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("items = 1081-beam scans");
}
BENCHMARK(BM_LaserScan)->Unit(benchmark::kMicrosecond);

// range(0) x range(1): image size.
void BM_RgbdFrame(benchmark::State& state) {
  static const HouseTour house;
  CameraModel camera;
  camera.width = static_cast<uint32_t>(state.range(0));
  camera.height = static_cast<uint32_t>(state.range(1));
  std::mt19937_64 rng(1);
  std::vector<int32_t> ids;
  std::size_t i = 0;
  for (auto _ : state) {
    // The same 16 poses spread over the tour for every image size. Rows are rendered on
    // every core, so wall time (UseRealTime) is what counts.
    const TimedPose& p = house.tour[(i++ % 16) * (house.tour.size() / 16)];
    const Scene scene(house.world, p.time);
    benchmark::DoNotOptimize(SimulateCamera(scene, p.pose, camera, 1.0, rng, &ids));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("items = RGB-D frames");
}
BENCHMARK(BM_RgbdFrame)->Args({640, 480})->Args({320, 240})->Args({160, 120})->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// A whole scenario frame: trajectory step, odometry, laser and ground truth.
void BM_ScenarioFrame(benchmark::State& state) {
  ScenarioOptions options;
  options.kind = ScenarioKind::kDays;
  auto runner = *ScenarioRunner::Create(options);
  for (auto _ : state) {
    std::optional<SimFrame> frame = runner->Next();
    if (!frame) {
      state.PauseTiming();
      runner = *ScenarioRunner::Create(options);
      state.ResumeTiming();
      continue;
    }
    benchmark::DoNotOptimize(frame);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("items = frames");
}
BENCHMARK(BM_ScenarioFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace semap::sim
