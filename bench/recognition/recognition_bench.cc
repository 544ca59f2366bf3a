// Per-view cost of the laser descriptors (thesis 4.4.1 and 4.4.4: PPLD 28 ms and TLD 5 ms
// per view on the robot's laptop), dictionary look-up, and graph-of-views similarity.

#include <random>

#include <benchmark/benchmark.h>

#include "bench/support/thesis_ratio.h"
#include "core/description/laser_descriptors.h"
#include "core/recognition/online_dictionary.h"
#include "core/recognition/similarity.h"
#include "eval/recognition_dataset.h"

namespace semap {
namespace {

// Laser views of a few catalogue objects, small and large, along approach-and-circle runs.
const std::vector<eval::LaserView>& Views() {
  static const std::vector<eval::LaserView>* views = [] {
    eval::DatasetOptions options;
    options.kind = sim::ScenarioKind::kApproach;
    options.runs_per_object = 2;
    options.object_types = {"armchair_red", "box_medium", "bin_round", "chair_blue", "luggage"};
    auto* all = new std::vector<eval::LaserView>();
    absl::StatusOr<std::vector<eval::RecordedRun>> runs = eval::RecordRuns(options);
    if (!runs.ok()) return all;
    for (const eval::RecordedRun& run : *runs) all->insert(all->end(), run.views.begin(), run.views.end());
    return all;
  }();
  return *views;
}

void SetPointCounter(benchmark::State& state) {
  double points = 0;
  for (const eval::LaserView& v : Views()) points += static_cast<double>(v.points.size());
  state.counters["points_per_view"] = points / static_cast<double>(Views().size());
}

// Describes the recorded views one after another, round and round.
template <typename Describe>
void DescribeEachView(benchmark::State& state, Describe describe) {
  Views();  // recorded once, outside the timing
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(describe(Views()[i++ % Views().size()].points));
  SetPointCounter(state);
}

void BM_Ppld(benchmark::State& state) {
  DescribeEachView(state, [](const auto& points) { return ComputePpld(points); });
  ThesisRatio(state, 28.0);
}
BENCHMARK(BM_Ppld)->Unit(benchmark::kMillisecond);

void BM_Tld(benchmark::State& state) {
  DescribeEachView(state, [](const auto& points) { return ComputeTld(points); });
  ThesisRatio(state, 5.0);
}
BENCHMARK(BM_Tld)->Unit(benchmark::kMillisecond);

void BM_Size(benchmark::State& state) {
  DescribeEachView(state, [](const auto& points) { return ComputeSize(points); });
}
BENCHMARK(BM_Size)->Unit(benchmark::kMicrosecond);

// Sparse random histograms of the TLD's 180 bins, like real views (most bins empty).
std::vector<float> RandomTld(std::mt19937_64& rng) {
  std::gamma_distribution<float> gamma(0.15f, 1.0f);
  std::vector<float> h(12 * 15);
  float sum = 0;
  for (float& v : h) sum += v = gamma(rng);
  for (float& v : h) v /= sum;
  return h;
}

// Look-up of a descriptor in a dictionary of N words (threshold 0.05, Table 5.2 precise
// TLD): what each new view costs once the dictionary has grown.
void BM_DictionaryFind(benchmark::State& state) {
  std::mt19937_64 rng(1);
  OnlineDictionary dictionary({DescriptorType::kTld, 0.05});
  while (dictionary.size() < static_cast<std::size_t>(state.range(0))) dictionary.Learn(RandomTld(rng));
  std::vector<std::vector<float>> queries;
  for (int i = 0; i < 64; ++i) queries.push_back(RandomTld(rng));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(dictionary.Find(queries[i++ % queries.size()]));
  state.counters["words"] = static_cast<double>(dictionary.size());
}
BENCHMARK(BM_DictionaryFind)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

// Two graphs-of-views of about N elements (nodes + edges) sharing half of them.
GraphOfViews RandomGraph(std::mt19937_64& rng, int elements, int shared_from) {
  GraphOfViews g;
  std::uniform_int_distribution<int> pick(shared_from, shared_from + elements / 2);
  const DescriptorType types[] = {DescriptorType::kTld, DescriptorType::kSize};
  while (static_cast<int>(g.size()) < elements) {
    const Word a{types[pick(rng) % 2], pick(rng)}, b{types[pick(rng) % 2], pick(rng)};
    g.AddNode(a);
    g.AddNode(b);
    if (static_cast<int>(g.size()) < elements) g.AddEdge(a, b);
  }
  return g;
}

void BM_GraphSimilarity(benchmark::State& state, const char* name) {
  std::mt19937_64 rng(2);
  const int elements = static_cast<int>(state.range(0));
  const GraphOfViews query = RandomGraph(rng, elements, 0), model = RandomGraph(rng, elements, elements / 4);
  const std::unique_ptr<GraphSimilarity> similarity = MakeGraphSimilarity(name);
  const std::vector<const GraphOfViews*> gallery = {&model};
  for (auto _ : state) benchmark::DoNotOptimize(similarity->Scores(query, gallery));
}
BENCHMARK_CAPTURE(BM_GraphSimilarity, intersection_size, "intersection_size")->Arg(50)->Arg(500)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GraphSimilarity, normalized_jmi, "normalized_jmi")->Arg(50)->Arg(500)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GraphSimilarity, max_component, "max_component")->Arg(50)->Arg(500)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GraphSimilarity, modalities_consensus, "modalities_consensus")->Arg(50)->Arg(500)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace semap
