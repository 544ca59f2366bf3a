#include "eval/clustering_experiments.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/memory/object_learning.h"

namespace semap::eval {
namespace {

struct Run {
  std::vector<std::pair<int, ClusteringCounts>> evolution;  // step, counts
  double late_step_us = 0.0;  // mean time of a learning step over the last tenth of the run
  ClusteringCounts final;
  ModelObjects object_of;  // true objects by model id
};

// Feeds the models in order to the learner, counting every `every` steps.
Run Learn(Clusterer& learner, const std::vector<SimulatedModel>& models, int every) {
  Run run;
  ModelObjects object_of;
  double late_seconds = 0.0;
  int late_steps = 0;
  const std::size_t late_from = models.size() - std::max<std::size_t>(1, models.size() / 10);
  for (std::size_t i = 0; i < models.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    const LearnResult r = learner.Learn(models[i].observation);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (i >= late_from) {
      late_seconds += seconds;
      ++late_steps;
    }
    TrackProvenance(r, models[i].object, object_of);
    if ((i + 1) % every == 0 || i + 1 == models.size()) {
      run.evolution.emplace_back(static_cast<int>(i + 1), CountClusters(learner.memory(), object_of));
    }
  }
  run.final = run.evolution.back().second;
  run.object_of = std::move(object_of);
  run.late_step_us = late_steps ? 1e6 * late_seconds / late_steps : 0.0;
  return run;
}

// The server's learning: each model recognised against the objects, learned, and the
// object memory following the learner (no positions here: appearance alone).
ClusteringCounts LearnObjects(const GraphClusterer::Options& learner_options,
                              const ObjectMemory::Options& object_options, const std::vector<SimulatedModel>& models) {
  ObjectLearning learning({learner_options, object_options, RefineOptions{}});
  ModelObjects object_of;
  const ObjectMemory::Where nowhere;
  for (const SimulatedModel& model : models) {
    TrackProvenance(learning.Learn(model.observation, nowhere).learned, model.object, object_of);
  }
  return CountObjects(learning.objects(), learning.learner_memory(), object_of);
}

std::vector<std::string> CountsRow(const ClusteringCounts& c) {
  return {absl::StrCat(c.clusters), absl::StrCat(c.correct),    absl::StrCat(c.corrupted), absl::StrCat(c.duplicates),
          absl::StrCat(c.singletons), absl::StrCat(c.learned), absl::StrCat(c.models),    absl::StrCat(c.edges)};
}

// One learner's row of a world, added to that learner's totals.
std::vector<std::string> WorldRow(const ClusteringSimulationOptions& world, double shared, const std::string& learner,
                                  const ClusteringCounts& counts, std::map<std::string, double>& totals) {
  std::vector<std::string> row = {absl::StrCat(world.seed), absl::StrFormat("%.2f", shared), learner};
  const std::vector<std::string> rest = CountsRow(counts);
  row.insert(row.end(), rest.begin(), rest.end());
  // The thesis's bar (6.4.2): every object learned, in one cluster each, none corrupted.
  const bool at_bar = counts.clusters == world.objects && counts.corrupted == 0 && counts.learned == world.objects;
  totals["worlds_at_bar"] += at_bar ? 1 : 0;
  totals["worlds_clusters"] += counts.clusters;
  totals["worlds_corrupted"] += counts.corrupted;
  totals["worlds_learned"] += counts.learned;
  return row;
}
const std::vector<std::string> kCountsHeader = {"clusters", "correct",  "corrupted", "duplicates",
                                                "singletons", "learned", "models",    "edges"};

Curves EvolutionCurves(const std::string& title, const Run& run) {
  Curves curves{title, "models learned", "clusters", {}, {}, 0.0, false};
  const std::vector<std::pair<std::string, int ClusteringCounts::*>> series = {
      {"clusters", &ClusteringCounts::clusters},   {"correct", &ClusteringCounts::correct},
      {"corrupted", &ClusteringCounts::corrupted}, {"duplicates", &ClusteringCounts::duplicates},
      {"singletons", &ClusteringCounts::singletons}, {"objects learned", &ClusteringCounts::learned}};
  for (const auto& [name, field] : series) {
    curves.names.push_back(name);
    auto& line = curves.lines.emplace_back();
    for (const auto& [step, counts] : run.evolution) line.emplace_back(step, counts.*field);
  }
  return curves;
}

void Headline(ExperimentOutput& out, const std::string& prefix, const Run& run) {
  out.headline[prefix + "_clusters"] = run.final.clusters;
  out.headline[prefix + "_correct"] = run.final.correct;
  out.headline[prefix + "_corrupted"] = run.final.corrupted;
  out.headline[prefix + "_duplicates"] = run.final.duplicates;
  out.headline[prefix + "_singletons"] = run.final.singletons;
  out.headline[prefix + "_learned"] = run.final.learned;
  out.headline[prefix + "_models_kept"] = static_cast<double>(run.final.models);
  out.headline[prefix + "_late_step_us"] = run.late_step_us;
}

}  // namespace

ExperimentOutput ClusteringEvolution(const ClusteringSimulationOptions& simulation, const ClusteringLearners& learners) {
  const std::vector<SimulatedModel> models = SimulateModels(simulation);
  GraphClusterer literal_learner(learners.literal), consolidating_learner(learners.consolidating);
  SequentialClusterer sequential_learner(learners.sequential);
  const Run graph_run = Learn(literal_learner, models, 10);
  const Run consolidating_run = Learn(consolidating_learner, models, 10);
  const Run sequential_run = Learn(sequential_learner, models, 10);
  ExperimentOutput out;
  out.name = "clustering_sim_evolution";
  out.table.header = {"learner", "step"};
  out.table.header.insert(out.table.header.end(), kCountsHeader.begin(), kCountsHeader.end());
  for (const auto& [name, run] : {std::pair<std::string, const Run*>{"graph", &graph_run},
                                  {"graph_consolidating", &consolidating_run},
                                  {"sequential", &sequential_run}}) {
    for (const auto& [step, counts] : run->evolution) {
      std::vector<std::string> row = {name, absl::StrCat(step)};
      const std::vector<std::string> rest = CountsRow(counts);
      row.insert(row.end(), rest.begin(), rest.end());
      out.table.rows.push_back(std::move(row));
    }
  }
  const std::string what = absl::StrCat(simulation.objects, " objects, ", simulation.models, " models");
  out.curves.push_back(EvolutionCurves("graph clustering as the thesis writes it: " + what, graph_run));
  out.curves.push_back(EvolutionCurves("graph clustering, consolidating: " + what, consolidating_run));
  out.curves.push_back(EvolutionCurves("sequential clustering: " + what, sequential_run));
  Headline(out, "graph_consolidating", consolidating_run);
  Headline(out, "graph", graph_run);
  Headline(out, "sequential", sequential_run);
  out.headline["objects"] = simulation.objects;
  return out;
}

ExperimentOutput ClusteringWorlds(const ClusteringSimulationOptions& simulation, const ClusteringLearners& learners,
                                  int worlds) {
  ExperimentOutput out;
  out.name = "clustering_sim_worlds";
  out.table.header = {"world_seed", "most_shared_views", "learner"};
  out.table.header.insert(out.table.header.end(), kCountsHeader.begin(), kCountsHeader.end());
  std::map<std::string, std::map<std::string, double>> totals;  // learner -> what -> sum
  for (int w = 0; w < worlds; ++w) {
    ClusteringSimulationOptions o = simulation;
    o.seed = simulation.seed + static_cast<uint64_t>(w);
    const SimulatedWorld world = SimulateWorld(o);
    const double shared = MostSharedViews(world.sequences);
    GraphClusterer literal(learners.literal), consolidating(learners.consolidating);
    SequentialClusterer sequential(learners.sequential);
    for (const auto& [name, learner] : {std::pair<std::string, Clusterer*>{"graph", &literal},
                                        {"graph_consolidating", &consolidating},
                                        {"sequential", &sequential}}) {
      const Run r = Learn(*learner, world.models, static_cast<int>(world.models.size()));
      out.table.rows.push_back(WorldRow(o, shared, name, r.final, totals[name]));
    }
    const ClusteringCounts objects = LearnObjects(learners.literal, learners.objects, world.models);
    out.table.rows.push_back(WorldRow(o, shared, "graph_objects", objects, totals["graph_objects"]));
  }
  for (const auto& [name, sums] : totals) {
    for (const auto& [what, value] : sums) out.headline[name + "_" + what] = value;
  }
  out.headline["worlds"] = worlds;
  return out;
}

ExperimentOutput ClusteringSweeps(const ClusteringSimulationOptions& base, const ClusteringLearners& learners,
                                  const std::vector<int>& objects) {
  ExperimentOutput out;
  out.name = "clustering_sim_sweeps";
  out.table.header = {"learner", "sweep", "objects", "models_given", "max_partial", "noise"};
  out.table.header.insert(out.table.header.end(), kCountsHeader.begin(), kCountsHeader.end());
  out.table.header.push_back("late_step_us");
  const std::vector<std::pair<std::string, const GraphClusterer::Options*>> graphs = {
      {"graph", &learners.literal}, {"graph_consolidating", &learners.consolidating}};
  Curves time_curve{"time per learning step against objects", "objects", "microseconds", {}, {}, 0.0, false};
  Curves memory_curve{"models kept against objects", "objects", "models", {}, {}, 0.0, false};
  for (const auto& [name, options] : graphs) {
    // Headline keys keep the literal learner's names unprefixed.
    const std::string prefix = name == "graph" ? "" : name + "_";
    auto run = [&](const std::string& sweep, const ClusteringSimulationOptions& o) {
      GraphClusterer learner(*options);
      const Run r = Learn(learner, SimulateModels(o), std::max(1, o.models / 10));
      std::vector<std::string> row = {name, sweep, absl::StrCat(o.objects), absl::StrCat(o.models),
                                      absl::StrCat(o.max_partial), absl::StrCat(o.noise)};
      const std::vector<std::string> rest = CountsRow(r.final);
      row.insert(row.end(), rest.begin(), rest.end());
      row.push_back(absl::StrFormat("%.1f", r.late_step_us));
      out.table.rows.push_back(std::move(row));
      return r;
    };
    time_curve.names.push_back(name);
    memory_curve.names.push_back(name);
    auto& time_line = time_curve.lines.emplace_back();
    auto& memory_line = memory_curve.lines.emplace_back();
    for (int n : objects) {
      ClusteringSimulationOptions o = base;
      o.objects = n;
      o.models = std::max(base.models, 20 * n);  // enough models per object to learn it
      const Run r = run("objects", o);
      time_line.emplace_back(n, r.late_step_us);
      memory_line.emplace_back(n, static_cast<double>(r.final.models));
      out.headline[absl::StrCat(prefix, "objects_", n, "_learned")] = r.final.learned;
      out.headline[absl::StrCat(prefix, "objects_", n, "_late_step_us")] = r.late_step_us;
      out.headline[absl::StrCat(prefix, "objects_", n, "_models_kept")] = static_cast<double>(r.final.models);
    }
    for (double partial : {0.1, 0.2, 0.3, 0.5}) {
      ClusteringSimulationOptions o = base;
      o.max_partial = partial;
      out.headline[absl::StrCat(prefix, "partial_", partial, "_learned")] = run("max_partial", o).final.learned;
    }
    for (double noise : {0.0, 0.05, 0.1, 0.2}) {
      ClusteringSimulationOptions o = base;
      o.noise = noise;
      out.headline[absl::StrCat(prefix, "noise_", noise, "_learned")] = run("noise", o).final.learned;
    }
  }
  out.curves.push_back(std::move(time_curve));
  out.curves.push_back(std::move(memory_curve));
  return out;
}

ExperimentOutput ClusteringOnApproachRuns(const std::vector<DescribedRun>& approach, const ClusteringLearners& learners,
                                          uint64_t seed) {
  std::mt19937_64 rng(seed);
  const WordedRuns words = LearnWords(approach, {DescriptorType::kTld, DescriptorType::kSize}, {0.05, 0.0025}, rng);
  std::set<std::string> names;
  for (const DescribedRun& r : approach) names.insert(r.subject);
  const std::vector<std::string> labels(names.begin(), names.end());
  std::vector<SimulatedModel> models;
  for (std::size_t r = 0; r < approach.size(); ++r) {
    const RunModels built = BuildModels(approach[r], words.words[r]);
    if (built.graph.empty()) continue;
    SimulatedModel m;
    m.object = static_cast<int>(std::lower_bound(labels.begin(), labels.end(), approach[r].subject) - labels.begin());
    m.observation.graph = built.graph;
    m.observation.length = built.views;
    models.push_back(std::move(m));
  }
  std::shuffle(models.begin(), models.end(), rng);
  ExperimentOutput out;
  out.name = "clustering_approach";
  out.table.header = {"learner", "threshold"};
  out.table.header.insert(out.table.header.end(), kCountsHeader.begin(), kCountsHeader.end());
  // The label-by-cluster matrix (Figures 6.14 and 6.18): per object, how many of its
  // uncorrupted clusters have 1, 2, ... models, and how many corrupted clusters hold some.
  auto matrix = [&](const std::string& title, const ClusterMemory& memory, const ModelObjects& object_of) {
    const std::size_t largest = learners.literal.max_models_per_cluster;
    Confusion c(title, labels);
    for (std::size_t k = 1; k <= largest; ++k) c.column_labels.push_back(k < largest ? absl::StrCat(k) : absl::StrCat(k, "+"));
    c.column_labels.push_back("corrupted");
    c.counts.assign(labels.size(), std::vector<int>(c.column_labels.size(), 0));
    for (const auto& [id, cluster] : memory.clusters()) {
      std::set<int> objects;
      for (ModelId m : cluster.members) objects.insert(object_of.at(m).begin(), object_of.at(m).end());
      if (objects.size() > 1) {
        for (int o : objects) ++c.counts[o].back();
      } else {
        ++c.counts[*objects.begin()][std::min(cluster.members.size(), largest) - 1];
      }
    }
    return c;
  };
  auto add_row = [&](const std::string& learner, const std::string& threshold, const Run& r) {
    std::vector<std::string> row = {learner, threshold};
    const std::vector<std::string> rest = CountsRow(r.final);
    row.insert(row.end(), rest.begin(), rest.end());
    out.table.rows.push_back(std::move(row));
  };
  // Figure 6.16: the sequential learner over its threshold.
  double best_threshold = 0.5;
  int best_margin = -1 << 30;
  for (double threshold : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9}) {
    SequentialClusterer learner(SequentialClusterer::Options{threshold});
    const Run r = Learn(learner, models, static_cast<int>(models.size()));
    add_row("sequential", absl::StrCat(threshold), r);
    // The thesis chose its threshold as "a good tradeoff between consolidated and
    // corrupted clusters".
    if (r.final.correct - r.final.corrupted > best_margin) {
      best_margin = r.final.correct - r.final.corrupted;
      best_threshold = threshold;
    }
  }
  SequentialClusterer sequential(SequentialClusterer::Options{best_threshold});
  GraphClusterer graph_learner(learners.literal), consolidating_learner(learners.consolidating);
  const Run sequential_run = Learn(sequential, models, 5);
  const Run graph_run = Learn(graph_learner, models, 5);
  const Run consolidating_run = Learn(consolidating_learner, models, 5);
  add_row("sequential_chosen", absl::StrCat(best_threshold), sequential_run);
  add_row("graph", "", graph_run);
  add_row("graph_consolidating", "", consolidating_run);
  out.curves.push_back(EvolutionCurves(absl::StrCat("sequential clustering (threshold ", best_threshold, ")"), sequential_run));
  out.curves.push_back(EvolutionCurves("graph clustering as the thesis writes it", graph_run));
  out.curves.push_back(EvolutionCurves("graph clustering, consolidating", consolidating_run));
  out.confusions.push_back(matrix(absl::StrCat("sequential clustering (threshold ", best_threshold, "): clusters by size"),
                                  sequential.memory(), sequential_run.object_of));
  out.confusions.push_back(matrix("graph clustering: clusters by size", graph_learner.memory(), graph_run.object_of));
  out.confusions.push_back(matrix("consolidating graph clustering: clusters by size", consolidating_learner.memory(),
                                  consolidating_run.object_of));
  Headline(out, "approach_graph", graph_run);
  Headline(out, "approach_graph_consolidating", consolidating_run);
  Headline(out, "approach_sequential", sequential_run);
  out.headline["approach_models"] = static_cast<double>(models.size());
  out.headline["approach_objects"] = static_cast<double>(labels.size());
  return out;
}

}  // namespace semap::eval
