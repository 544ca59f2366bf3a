#include "eval/clustering_simulation.h"

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "core/recognition/graph_of_views.h"

namespace semap::eval {

SimulatedWorld SimulateWorld(const ClusteringSimulationOptions& options) {
  std::mt19937_64 rng(options.seed);
  const int n = options.sequence_length;
  // Views 0 .. n-1 form the shared base sequence; each object's own views follow; noise
  // views come from far above, each used once.
  std::vector<std::vector<int32_t>> sequences(options.objects);
  int32_t next_view = n;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> run_length(1, 10);
  for (auto& sequence : sequences) {
    const double share = unit(rng) * options.resemblance;  // "up to" the resemblance
    while (static_cast<int>(sequence.size()) < n) {
      const int run = std::min(run_length(rng), n - static_cast<int>(sequence.size()));
      const bool shared = unit(rng) < share;
      for (int k = 0; k < run; ++k) {
        const auto position = static_cast<int32_t>(sequence.size());
        sequence.push_back(shared ? position : next_view++);
      }
    }
  }
  int32_t noise_view = 1 << 28;
  SimulatedWorld world;
  std::vector<SimulatedModel>& models = world.models;
  models.reserve(options.models);
  std::uniform_int_distribution<int> object(0, options.objects - 1);
  std::uniform_int_distribution<int> start(0, n - 1);
  const int longest = std::max(2, static_cast<int>(options.max_partial * n));
  std::uniform_int_distribution<int> length(2, longest);
  for (int i = 0; i < options.models; ++i) {
    SimulatedModel m;
    m.object = object(rng);
    const int from = start(rng), count = length(rng);
    std::vector<int32_t> views;
    for (int k = 0; k < count; ++k) views.push_back(sequences[m.object][(from + k) % n]);
    const auto noisy = static_cast<int>(std::lround(options.noise * count));
    std::uniform_int_distribution<int> where(0, count - 1);
    for (int k = 0; k < noisy; ++k) views[where(rng)] = noise_view++;
    GraphOfViewsBuilder builder;
    for (int32_t v : views) builder.AddFrame(0, {{DescriptorType::kTld, v}});
    m.observation.graph = builder.graph();
    m.observation.length = count;
    models.push_back(std::move(m));
  }
  world.sequences = std::move(sequences);
  return world;
}

std::vector<SimulatedModel> SimulateModels(const ClusteringSimulationOptions& options) {
  return SimulateWorld(options).models;
}

double MostSharedViews(const std::vector<std::vector<int32_t>>& sequences) {
  std::vector<std::set<int32_t>> views;
  for (const auto& s : sequences) views.emplace_back(s.begin(), s.end());
  double most = 0.0;
  for (std::size_t a = 0; a < views.size(); ++a) {
    for (std::size_t b = a + 1; b < views.size(); ++b) {
      std::size_t common = 0;
      for (int32_t v : views[a]) common += views[b].contains(v);
      const std::size_t smaller = std::min(views[a].size(), views[b].size());
      if (smaller > 0) most = std::max(most, static_cast<double>(common) / static_cast<double>(smaller));
    }
  }
  return most;
}

void TrackProvenance(const LearnResult& result, int object, ModelObjects& objects) {
  objects[result.model] = {object};
  for (const LearnResult::Merge& m : result.merges) {
    std::set<int> both = objects[m.first];
    both.insert(objects[m.second].begin(), objects[m.second].end());
    objects[m.merged] = std::move(both);
  }
}

namespace {

// The counts for groups of the memory's models (clusters, or objects).
ClusteringCounts CountGroups(const std::vector<const std::set<ModelId>*>& groups, const ClusterMemory& memory,
                             const ModelObjects& object_of) {
  ClusteringCounts counts;
  counts.models = memory.models().size();
  counts.edges = memory.EdgeCount();
  std::map<int, int> uncorrupted_per_object;
  std::set<int> learned;
  for (const std::set<ModelId>* members : groups) {
    ++counts.clusters;
    std::set<int> objects;
    for (ModelId m : *members) objects.insert(object_of.at(m).begin(), object_of.at(m).end());
    if (objects.size() > 1) {
      ++counts.corrupted;
      continue;
    }
    ++uncorrupted_per_object[*objects.begin()];
    if (members->size() == 1) {
      ++counts.singletons;
    } else {
      ++counts.correct;
      learned.insert(*objects.begin());
    }
  }
  for (const auto& [object, n] : uncorrupted_per_object) counts.duplicates += n - 1;
  counts.learned = static_cast<int>(learned.size());
  return counts;
}

}  // namespace

ClusteringCounts CountClusters(const ClusterMemory& memory, const ModelObjects& object_of) {
  std::vector<const std::set<ModelId>*> groups;
  for (const auto& [id, cluster] : memory.clusters()) groups.push_back(&cluster.members);
  return CountGroups(groups, memory, object_of);
}

ClusteringCounts CountObjects(const ObjectMemory& objects, const ClusterMemory& memory, const ModelObjects& object_of) {
  std::vector<const std::set<ModelId>*> groups;
  for (const auto& [id, object] : objects.objects()) {
    if (object.alive() && !object.models.empty()) groups.push_back(&object.models);
  }
  return CountGroups(groups, memory, object_of);
}

}  // namespace semap::eval
