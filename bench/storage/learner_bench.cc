// Cost of storing the learner after one learning step (the server does it for every
// ended track), against the size of the memory, on a real file in WAL mode.

#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "core/learning/graph_clusterer.h"
#include "eval/clustering_simulation.h"
#include "storage/learner_repository.h"
#include "storage/site_repository.h"

namespace semap::storage {
namespace {

void BM_SaveLearnerAfterAStep(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("semap-learner-bench-" + std::to_string(getpid()) + ".db")).string();
  {
    auto db = Database::Open(path);
    if (!db.ok()) {
      state.SkipWithError(std::string(db.status().message()).c_str());
      return;
    }
    SiteRepository(**db).Create({"bench", "", 0.05, 0}).IgnoreError();
    LearnerRepository repo(**db);
    eval::ClusteringSimulationOptions simulation;
    simulation.models = static_cast<int>(state.range(0)) + 512;
    const std::vector<eval::SimulatedModel> models = eval::SimulateModels(simulation);
    GraphClusterer learner(GraphClusterer::Options{});
    std::size_t i = 0;
    for (; i < static_cast<std::size_t>(state.range(0)); ++i) learner.Learn(models[i].observation);
    if (!repo.Save("bench", "graph", learner.memory(), 0.0).ok()) state.SkipWithError("first save failed");
    for (auto _ : state) {
      state.PauseTiming();
      learner.Learn(models[i++ % models.size()].observation);
      state.ResumeTiming();
      if (!repo.Save("bench", "graph", learner.memory(), 0.0).ok()) state.SkipWithError("save failed");
    }
    state.counters["models"] = static_cast<double>(learner.memory().models().size());
    state.counters["clusters"] = static_cast<double>(learner.memory().clusters().size());
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}
BENCHMARK(BM_SaveLearnerAfterAStep)->Arg(200)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semap::storage
