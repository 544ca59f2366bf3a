#ifndef SEMAP_EVAL_CLUSTERING_EXPERIMENTS_H_
#define SEMAP_EVAL_CLUSTERING_EXPERIMENTS_H_

#include <vector>

#include "core/learning/graph_clusterer.h"
#include "core/learning/sequential_clusterer.h"
#include "core/memory/object_memory.h"
#include "eval/clustering_simulation.h"
#include "eval/described_runs.h"
#include "eval/experiment_output.h"

namespace semap::eval {

// The learners every clustering experiment compares: graph clustering as the thesis
// writes it, our consolidating variant, and sequential clustering.
struct ClusteringLearners {
  GraphClusterer::Options literal;
  GraphClusterer::Options consolidating = GraphClusterer::Options::Consolidating();
  SequentialClusterer::Options sequential;
  // The server's object memory, kept over the literal learner as SitePipeline runs it.
  ObjectMemory::Options objects;
};

// The simulated learning of thesis 6.4.2 (Figures 6.12 and 6.15): the evolution of the
// memory as each learner learns the simulated models one by one.
ExperimentOutput ClusteringEvolution(const ClusteringSimulationOptions& simulation, const ClusteringLearners& learners);

// The same simulation in `worlds` worlds (seeds from simulation.seed on): how alike each
// world's objects are, and each learner's final counts; the headline counts the worlds
// where a learner reaches the thesis's result (every object in one uncorrupted cluster).
ExperimentOutput ClusteringWorlds(const ClusteringSimulationOptions& simulation, const ClusteringLearners& learners,
                                  int worlds);

// Sweeps of the simulation for both graph learners: the number of objects, the partial
// length and the noise; for each, the final counts, the time per learning step late in
// the run, and the memory.
ExperimentOutput ClusteringSweeps(const ClusteringSimulationOptions& base, const ClusteringLearners& learners,
                                  const std::vector<int>& objects);

// Thesis 6.4.3 (Figures 6.16 to 6.18): sequential against graph clustering of the models
// of approach-and-circle runs given in a random order, with the label-by-cluster matrices.
ExperimentOutput ClusteringOnApproachRuns(const std::vector<DescribedRun>& approach, const ClusteringLearners& learners,
                                          uint64_t seed);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_CLUSTERING_EXPERIMENTS_H_
