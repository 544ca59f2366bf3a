// Cost of object learning (thesis 6.3.3 claims a cost linear in the number of clusters):
// one learning step against the number of models in memory, and classification against
// the number of clusters.

#include <benchmark/benchmark.h>

#include "core/learning/graph_clusterer.h"
#include "eval/clustering_simulation.h"

namespace semap {
namespace {

// A memory of `models` simulated models of models/20 objects, in clusters of five chained
// by edges, as a converged literal learner holds them; and fresh candidates.
struct Memory {
  explicit Memory(int models) {
    eval::ClusteringSimulationOptions options;
    options.objects = std::max(1, models / 20);
    options.models = models + 256;
    options.seed = 9;
    std::vector<eval::SimulatedModel> all = eval::SimulateModels(options);
    std::sort(all.begin(), all.begin() + models, [](const auto& a, const auto& b) { return a.object < b.object; });
    std::vector<ModelId> group;
    for (int i = 0; i < models; ++i) {
      const ModelId id = memory.AddModel(all[i].observation);
      if (!group.empty()) memory.SetEdge(group.back(), id, 0.2);
      group.push_back(id);
      if (group.size() == 5 || i + 1 == models || all[i + 1].object != all[i].object) {
        memory.NewCluster({group.begin(), group.end()});
        group.clear();
      }
    }
    for (int i = models; i < models + 256; ++i) candidates.push_back(all[i].observation);
  }
  ClusterMemory memory;
  std::vector<Observation> candidates;
};

void BM_LearnStep(benchmark::State& state) {
  const Memory prepared(static_cast<int>(state.range(0)));
  GraphClusterer learner(GraphClusterer::Options{});
  learner.mutable_memory() = prepared.memory;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(learner.Learn(prepared.candidates[i++ % prepared.candidates.size()]));
  state.counters["models"] = static_cast<double>(learner.memory().models().size());
  state.counters["clusters"] = static_cast<double>(learner.memory().clusters().size());
}
BENCHMARK(BM_LearnStep)->RangeMultiplier(10)->Range(100, 100000)->Unit(benchmark::kMicrosecond);

void BM_Classify(benchmark::State& state) {
  const Memory prepared(static_cast<int>(5 * state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Classify(prepared.candidates[i++ % prepared.candidates.size()].graph, prepared.memory));
  }
  state.counters["clusters"] = static_cast<double>(prepared.memory.clusters().size());
}
BENCHMARK(BM_Classify)->RangeMultiplier(10)->Range(10, 10000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace semap
