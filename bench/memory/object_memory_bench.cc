// The object memory's queries at 10^4 objects and 10^6 sightings (WhereIs, ListObjects,
// ObjectsNear), what looking for objects gone from their places costs a scan, one
// learning step with the object memory following it at 10^4 models, and what to look at
// again (SuggestLooks) at 10^3 and 10^4 models in a 60 m hall, and a refinement with
// hindsight at 10^3 and 10^4 observations.

#include <map>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>

#include "absl/strings/str_cat.h"
#include "core/learning/graph_clusterer.h"
#include "core/memory/look_suggestions.h"
#include "core/memory/object_learning.h"
#include "core/memory/object_memory.h"
#include "core/memory/object_queries.h"
#include "eval/clustering_simulation.h"
#include "robot-agent/sim/segment_world.h"

namespace semap {
namespace {

constexpr int kObjects = 10000;
constexpr int kSightingsPerObject = 100;  // 10^6 in all
constexpr double kSiteSize = 100.0;       // metres

// 10^4 named objects, each seen 100 times around a few usual places of a 100 m site.
const ObjectMemory& QueriedMemory() {
  static const ObjectMemory* memory = [] {
    auto* m = new ObjectMemory(ObjectMemory::Options{});
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> site(0, kSiteSize), jitter(-0.2, 0.2);
    for (int id = 1; id <= kObjects; ++id) {
      LearnedObject o;
      o.id = static_cast<ObjectId>(id);
      o.label = absl::StrCat("object ", id);
      const Eigen::Vector2d homes[3] = {{site(rng), site(rng)}, {site(rng), site(rng)}, {site(rng), site(rng)}};
      for (int k = 0; k < kSightingsPerObject; ++k) {
        ObjectSighting s;
        s.object = o.id;
        s.position = homes[k % 3] + Eigen::Vector2d(jitter(rng), jitter(rng));
        s.seen_at = 1000.0 + k;
        AddToPlaces(o.places, s.position, s.seen_at, m->options().places);
        o.recent.push_front(s);
        if (o.recent.size() > m->options().recent_sightings) o.recent.pop_back();
        o.last = s;
        ++o.sighting_count;
      }
      (void)m->Restore(std::move(o));
    }
    return m;
  }();
  return *memory;
}

void BM_WhereIsByLabel(benchmark::State& state) {
  const ObjectMemory& memory = QueriedMemory();
  int i = 0;
  for (auto _ : state) {
    const LearnedObject* o = memory.FindByLabel(absl::StrCat("object ", 1 + (i++ * 7919) % kObjects));
    benchmark::DoNotOptimize(RankPlaces(*o, 2000.0, 5, memory.options().places));
  }
  state.counters["objects"] = kObjects;
  state.counters["sightings"] = kObjects * kSightingsPerObject;
}
BENCHMARK(BM_WhereIsByLabel)->Unit(benchmark::kMicrosecond);

void BM_ListObjectsPage(benchmark::State& state) {
  const ObjectMemory& memory = QueriedMemory();
  ObjectFilter filter;
  if (state.range(0)) filter.region = {{0, 0}, {kSiteSize / 10, kSiteSize / 10}};  // 1 % of the site
  ObjectId after = 0;
  for (auto _ : state) {
    const ObjectPage page = ListObjects(memory, filter, after, 100);
    after = page.next_after;
    benchmark::DoNotOptimize(page);
  }
}
BENCHMARK(BM_ListObjectsPage)->Arg(0)->Arg(1)->ArgNames({"region"})->Unit(benchmark::kMicrosecond);

void BM_ObjectsNear(benchmark::State& state) {
  const ObjectMemory& memory = QueriedMemory();
  for (auto _ : state) benchmark::DoNotOptimize(ObjectsNear(memory, {50, 50}, 2.0, 100));
}
BENCHMARK(BM_ObjectsNear)->Unit(benchmark::kMicrosecond);

// What each scan costs the object memory: looking at the last place of every object
// within 4 m (about 50 of the 10^4 here). The walls 1 m away hide them all, so nothing
// is counted gone and every scan does the same work.
void BM_LookAround(benchmark::State& state) {
  ObjectMemory memory = QueriedMemory();
  LaserScan scan;
  scan.angle_min = -3.14159f;
  scan.angle_increment = 2 * 3.14159f / 720;
  scan.range_max = 30.0f;
  scan.ranges.assign(720, 1.0f);
  for (auto _ : state) benchmark::DoNotOptimize(memory.LookAround(scan, Pose2{50, 50, 0}, 3000.0));
  state.counters["objects"] = kObjects;
}
BENCHMARK(BM_LookAround)->Unit(benchmark::kMicrosecond);

// A learner and object memory that have learned `models` simulated observations of
// models/20 objects (the learner keeps fewer models: it discards and forgets); each
// iteration is one more step of ObjectLearning, as the server takes it.
void BM_LearnStepWithObjectMemory(benchmark::State& state) {
  const int models = static_cast<int>(state.range(0));
  eval::ClusteringSimulationOptions options;
  options.objects = std::max(1, models / 20);
  options.models = models + 512;
  options.seed = 9;
  const std::vector<eval::SimulatedModel> all = eval::SimulateModels(options);
  ObjectLearning learning({});  // the server's learner and object memory
  ObjectMemory::Where where;
  where.known = true;
  for (int i = 0; i < models; ++i) learning.Learn(all[i].observation, where);
  learning.mutable_objects().ClearDirty();
  std::size_t i = models;
  for (auto _ : state) {
    benchmark::DoNotOptimize(learning.Learn(all[i].observation, where));
    if (++i == all.size()) i = models;
  }
  state.counters["models"] = static_cast<double>(learning.learner_memory().models().size());
  state.counters["objects"] = static_cast<double>(learning.objects().objects().size());
}
BENCHMARK(BM_LearnStepWithObjectMemory)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->Iterations(200);

// A 60 m square hall with a wall across half of it, scanned without noise from a 5 m grid
// of places: 1440 000 cells, most of them known free.
const OccupancyGrid& Hall() {
  static const OccupancyGrid* grid = [] {
    constexpr double kSide = 60.0, kRange = 30.0;
    constexpr int kBeams = 1440;
    sim::SegmentWorld world;
    world.AddRectangle({0, 0}, {kSide, kSide});
    world.AddSegment({kSide / 2, 0}, {kSide / 2, kSide / 2});
    LaserScan scan;
    scan.angle_min = -3.14159265f;
    scan.angle_increment = 2 * 3.14159265f / kBeams;
    scan.range_min = 0.05f;
    scan.range_max = static_cast<float>(kRange);
    scan.ranges.resize(kBeams);
    auto* g = new OccupancyGrid(OccupancyGrid::Options{});
    for (double x = 2.5; x < kSide; x += 5) {
      for (double y = 2.5; y < kSide; y += 5) {
        for (int b = 0; b < kBeams; ++b) {
          const double a = scan.BeamAngle(static_cast<std::size_t>(b));
          scan.ranges[b] = static_cast<float>(world.CastRay({x, y}, {std::cos(a), std::sin(a)}, kRange).value_or(kRange));
        }
        for (int k = 0; k < 3; ++k) g->InsertScan({x, y, 0.0}, scan);
      }
    }
    return g;
  }();
  return *grid;
}

// `models` simulated observations of models/20 things, each learned at a random place of
// the hall, seen from one random side; then SuggestLooks for 5 looks from the middle.
void BM_SuggestLooks(benchmark::State& state) {
  const int models = static_cast<int>(state.range(0));
  eval::ClusteringSimulationOptions options;
  options.objects = std::max(1, models / 20);
  options.models = models;
  options.seed = 11;
  const std::vector<eval::SimulatedModel> all = eval::SimulateModels(options);
  ObjectLearning learning({});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> place(1.5, 58.5);
  std::uniform_int_distribution<int> side(0, kViewSectors - 1);
  for (int i = 0; i < models; ++i) {
    ObjectMemory::Where where;
    where.known = true;
    where.position = {place(rng), place(rng)};
    where.seen_from = ViewSectors{1} << side(rng);
    where.now = i;
    learning.Learn(all[i].observation, where);
  }
  const OccupancyGrid& hall = Hall();
  std::size_t looks = 0;
  for (auto _ : state) {
    absl::StatusOr<std::vector<LookSuggestion>> suggested =
        SuggestLooks(learning.objects(), hall, {30, 45, 0}, 5, LookOptions{});
    looks = suggested.ok() ? suggested->size() : 0;
    benchmark::DoNotOptimize(suggested);
  }
  state.counters["objects"] = static_cast<double>(learning.objects().objects().size());
  state.counters["looks"] = static_cast<double>(looks);
}
BENCHMARK(BM_SuggestLooks)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(10);

// A site of `models` simulated observations of models/20 things over 8 days in the hall:
// each thing stands at a place of its own, and a third of them are moved to another on day
// 5 (the simulated things share words, so the on-line step also joins some of them
// wrongly). Each iteration learns it afresh (not timed) and refines it once: what a
// site's first refinement after a week costs.
void LearnWeek(ObjectLearning& learning, const std::vector<eval::SimulatedModel>& all) {
  constexpr int kDays = 8, kMovedFromDay = 4;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> place(1.5, 58.5);
  std::map<int, std::pair<Eigen::Vector2d, Eigen::Vector2d>> where_of;  // thing -> before, after the move
  for (const eval::SimulatedModel& m : all) {
    where_of.try_emplace(m.object, Eigen::Vector2d(place(rng), place(rng)), Eigen::Vector2d(place(rng), place(rng)));
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    const int day = static_cast<int>(i * kDays / all.size());
    const auto& [before, after] = where_of.at(all[i].object);
    ObjectMemory::Where where;
    where.known = true;
    where.position = day >= kMovedFromDay && all[i].object % 3 == 0 ? after : before;
    where.session_id = absl::StrCat("day", day);
    where.track_id = i;
    where.now = static_cast<double>(i);
    learning.Learn(all[i].observation, where);
  }
}

void BM_Refine(benchmark::State& state) {
  const int models = static_cast<int>(state.range(0));
  eval::ClusteringSimulationOptions options;
  options.objects = std::max(1, models / 20);
  options.models = models;
  options.seed = 13;
  const std::vector<eval::SimulatedModel> all = eval::SimulateModels(options);
  RefineResult last;
  std::size_t objects = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto learning = std::make_unique<ObjectLearning>(ObjectLearning::Options{});
    LearnWeek(*learning, all);
    objects = learning->objects().objects().size();
    state.ResumeTiming();
    last = learning->Refine(1e9);
    benchmark::DoNotOptimize(last);
    state.PauseTiming();
    learning.reset();
    state.ResumeTiming();
  }
  state.counters["observations"] = static_cast<double>(last.observations);
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["split_off"] = static_cast<double>(last.parts_split_off);
  state.counters["merges"] = static_cast<double>(last.merges);
}
BENCHMARK(BM_Refine)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace semap
