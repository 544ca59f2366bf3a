#ifndef SEMAP_EVAL_CLUSTERING_SIMULATION_H_
#define SEMAP_EVAL_CLUSTERING_SIMULATION_H_

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "core/learning/classifier.h"
#include "core/learning/cluster_memory.h"
#include "core/memory/object_memory.h"

namespace semap::eval {

// The simulation of thesis 6.4.2: each object is a random cyclic sequence of view ids (the
// views all around it); objects share runs of their sequences up to a resemblance; a
// partial model is a random stretch of one sequence with some views replaced by noise,
// made into a graph-of-views (consecutive views joined).
struct ClusteringSimulationOptions {
  int objects = 10;
  int sequence_length = 100;  // views around one object
  double resemblance = 0.5;   // each object shares up to this share of its sequence
  int models = 2000;
  double max_partial = 0.3;   // a partial model covers at most this share of its sequence
  double noise = 0.05;        // share of a partial model's views replaced by noise
  uint64_t seed = 1;
};

struct SimulatedModel {
  int object = 0;  // ground truth, never shown to the learner
  Observation observation;
};

// The objects' view sequences and the partial models drawn from them.
struct SimulatedWorld {
  std::vector<std::vector<int32_t>> sequences;  // per object, its views all around it
  std::vector<SimulatedModel> models;
};
SimulatedWorld SimulateWorld(const ClusteringSimulationOptions& options);
std::vector<SimulatedModel> SimulateModels(const ClusteringSimulationOptions& options);

// How alike the world's two most alike objects are: the largest share of one object's
// views that another object also has. "Up to 50 % resemblance" lets this reach 0.45 in
// some worlds and stay under 0.1 in others, and a partial model that lies wholly in
// what two objects share cannot be told apart by any learner.
double MostSharedViews(const std::vector<std::vector<int32_t>>& sequences);

// The state of a memory against the ground truth, with the thesis's counts (Figure 6.15).
struct ClusteringCounts {
  int clusters = 0;
  int correct = 0;     // two or more models, all of one object
  int corrupted = 0;   // models of more than one object
  int duplicates = 0;  // uncorrupted clusters of an object beyond its first
  int singletons = 0;  // one model
  int learned = 0;     // objects with at least one correct cluster
  std::size_t models = 0, edges = 0;  // what the memory holds
};
// The true objects behind each model id: one for a learned model, several for a union of
// models of different objects.
using ModelObjects = std::map<ModelId, std::set<int>>;
// Records one learning step's provenance: the candidate's object, and unions.
void TrackProvenance(const LearnResult& result, int object, ModelObjects& objects);
ClusteringCounts CountClusters(const ClusterMemory& memory, const ModelObjects& objects);
// The same counts for the objects of an object memory kept over the learner (a "cluster"
// is then an object: the models it owns).
ClusteringCounts CountObjects(const ObjectMemory& objects, const ClusterMemory& memory, const ModelObjects& object_of);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_CLUSTERING_SIMULATION_H_
