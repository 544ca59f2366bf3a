// Per-scan cost of the static map and the detectors on 1081-beam scans of the simulated
// house, beside the thesis's Table 3.1 figures (3.5.2: detector 0.7 ms, tracking 0.1 ms,
// on the robot's laptop). The ratio counter is ours / thesis.

#include <benchmark/benchmark.h>

#include "bench/support/thesis_ratio.h"
#include "core/localisation/localiser.h"
#include "core/mapping/distance_field.h"
#include "core/mapping/static_map.h"
#include "core/perception/novelty_detector.h"
#include "core/perception/scan_segmenter.h"
#include "core/perception/tracker.h"
#include "core/sensors/scan_points.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"

namespace semap {
namespace {

// The first day of the house mapped from true poses, and frames of the second day.
struct House {
  House() {
    auto runner = *sim::ScenarioRunner::Create(sim::HouseDays(1, 2));
    frames = sim::MapRunsFromTruth(*runner, 1, map);
    field.Update(map.grid());
  }
  std::vector<Eigen::Vector2d> Endpoints(const sim::SimFrame& f) const {
    return ScanEndpoints(*f.frame.scan, f.truth.robot_pose);
  }
  StaticMap map{StaticMap::Options{}};
  // Keeping the localiser's likelihoods, as the server's field does.
  DistanceField field{FieldOptions()};
  std::vector<sim::SimFrame> frames;

 private:
  static DistanceField::Options FieldOptions() {
    DistanceField::Options options;
    options.likelihood_sigma_m = Localiser::Options{}.likelihood_sigma_m;
    return options;
  }
};

const House& TheHouse() {
  static const House* house = new House();
  return *house;
}

void BM_StaticMapUpdate(benchmark::State& state) {
  const House& house = TheHouse();
  StaticMap map{StaticMap::Options{}};
  std::size_t i = 0;
  for (auto _ : state) {
    const sim::SimFrame& f = house.frames[i++ % house.frames.size()];
    map.InsertScan(f.truth.robot_pose, *f.frame.scan);
  }
}
BENCHMARK(BM_StaticMapUpdate)->Unit(benchmark::kMicrosecond);

// The check every frame makes before it may grow the map (StaticMap::CheckExtent: the
// tiles its beams reach against the map's side limit), on the mapped house.
void BM_MapExtentCheck(benchmark::State& state) {
  const House& house = TheHouse();
  std::size_t i = 0;
  for (auto _ : state) {
    const sim::SimFrame& f = house.frames[i++ % house.frames.size()];
    benchmark::DoNotOptimize(house.map.CheckExtent(f.truth.robot_pose, *f.frame.scan, "odometry"));
  }
}
BENCHMARK(BM_MapExtentCheck)->Unit(benchmark::kMicrosecond);

// A full recomputation, as after a change of the occupied cells.
void BM_DistanceFieldUpdate(benchmark::State& state) {
  const House& house = TheHouse();
  for (auto _ : state) {
    DistanceField field{DistanceField::Options{}};
    benchmark::DoNotOptimize(field.Update(house.map.grid()));
  }
}
BENCHMARK(BM_DistanceFieldUpdate)->Unit(benchmark::kMicrosecond);

void BM_NoveltyDetection(benchmark::State& state) {
  const House& house = TheHouse();
  const NoveltyDetector detector(NoveltyDetector::Options{});
  std::vector<std::vector<Eigen::Vector2d>> endpoints;
  for (std::size_t i = 0; i < house.frames.size(); i += 7) endpoints.push_back(house.Endpoints(house.frames[i]));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(detector.Detect(house.field, endpoints[i++ % endpoints.size()]));
  ThesisRatio(state, 0.7);
}
BENCHMARK(BM_NoveltyDetection)->Unit(benchmark::kMicrosecond);

void BM_Segmentation(benchmark::State& state) {
  const House& house = TheHouse();
  const ScanSegmenter segmenter(ScanSegmenter::Options{});
  std::size_t i = 0;
  for (auto _ : state) {
    const sim::SimFrame& f = house.frames[(i += 7) % house.frames.size()];
    benchmark::DoNotOptimize(segmenter.Segment(*f.frame.scan, f.truth.robot_pose));
  }
  ThesisRatio(state, 0.7);
}
BENCHMARK(BM_Segmentation)->Unit(benchmark::kMicrosecond);

void BM_Tracking(benchmark::State& state) {
  const House& house = TheHouse();
  const NoveltyDetector detector(NoveltyDetector::Options{});
  std::vector<std::vector<Detection>> per_frame;
  for (const sim::SimFrame& f : house.frames) {
    std::vector<Detection> detections;
    for (PointCluster& c : detector.Detect(house.field, house.Endpoints(f))) {
      detections.push_back({DetectionSource::kNovelty, c.points, c.centre});
    }
    per_frame.push_back(std::move(detections));
  }
  Tracker tracker(Tracker::Options{});
  std::size_t i = 0;
  double time = 0.0;
  for (auto _ : state) {
    const std::size_t k = i++ % per_frame.size();
    time += 1.0 / 8.0;
    benchmark::DoNotOptimize(tracker.Process(per_frame[k], house.frames[k].truth.robot_pose, time, i));
  }
  ThesisRatio(state, 0.1);
}
BENCHMARK(BM_Tracking)->Unit(benchmark::kMicrosecond);

// One localiser update once localised (tracking: the newest scan matched by Gauss-Newton,
// and a few uniform hypotheses refined as a challenger) and one while searching (2000
// uniform hypotheses, the best and the rival refined), against the thesis's 50 ms.
void LocaliserStep(benchmark::State& state, bool localised) {
  const House& house = TheHouse();
  const FreeCells free(house.map.grid());
  Localiser localiser(Localiser::Options{});
  if (localised) {
    localiser.SetGuess({});
    for (int k = 0; k < 40; ++k) {
      const sim::SimFrame& f = house.frames[k];
      localiser.Update(f.truth.robot_pose, *f.frame.scan, house.field, free);
    }
    if (!localiser.estimate().localised) state.SkipWithError("did not localise");
  }
  std::size_t i = 40;
  for (auto _ : state) {
    const sim::SimFrame& f = house.frames[i++ % house.frames.size()];
    benchmark::DoNotOptimize(localiser.Update(f.truth.robot_pose, *f.frame.scan, house.field, free, &house.map.grid()));
    if (!localised) {
      state.PauseTiming();
      localiser = Localiser(Localiser::Options{});
      state.ResumeTiming();
    }
  }
  ThesisRatio(state, 50.0);
}
void BM_LocaliserTracking(benchmark::State& state) { LocaliserStep(state, true); }
void BM_LocaliserSearching(benchmark::State& state) { LocaliserStep(state, false); }
BENCHMARK(BM_LocaliserTracking)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocaliserSearching)->Unit(benchmark::kMillisecond);

// A whole placement: a robot of the second day found from scratch, from each of several
// points of its tour, until localised. The fleet's first seconds are 25 of these at once;
// the counter `updates` is how many frames each took and `s_per_update` the time a frame
// (the Time column is a whole placement).
void BM_LocaliserPlacing(benchmark::State& state) {
  const House& house = TheHouse();
  const FreeCells free(house.map.grid());
  constexpr std::size_t kStarts = 8;
  constexpr std::size_t kMaxUpdates = 400;
  std::size_t updates = 0;
  std::size_t placements = 0;
  for (auto _ : state) {
    const std::size_t start = (placements++ % kStarts) * house.frames.size() / kStarts;
    Localiser localiser(Localiser::Options{});
    for (std::size_t k = 0; k < kMaxUpdates; ++k) {
      const sim::SimFrame& f = house.frames[(start + k) % house.frames.size()];
      ++updates;
      if (localiser.Update(f.truth.robot_pose, *f.frame.scan, house.field, free, &house.map.grid()).localised) break;
    }
  }
  state.counters["updates"] = benchmark::Counter(static_cast<double>(updates) / static_cast<double>(placements));
  state.counters["s_per_update"] = benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LocaliserPlacing)->Iterations(16)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semap
