#ifndef SEMAP_CORE_LEARNING_CLASSIFIER_H_
#define SEMAP_CORE_LEARNING_CLASSIFIER_H_

#include <vector>

#include "core/learning/cluster_memory.h"

namespace semap {

struct ClusterScore {
  ClusterId cluster = 0;
  double inclusion = 0.0;
};

// Thesis Algorithm 3: every cluster with the inclusion (6.2) of the candidate in its
// merged model, best first (the older cluster first on ties).
std::vector<ClusterScore> Classify(const GraphOfViews& candidate, const ClusterMemory& memory);

// What one learning step did with a candidate, as the server reports it.
struct LearnResult {
  ModelId model = 0;          // the id the candidate got
  bool kept = true;           // false: discarded, wholly included in a model in memory
  ClusterId recognised = 0;   // the best cluster before learning, 0 if memory was empty
  double score = 0.0;         // its inclusion
  ClusterId cluster = 0;      // the cluster the candidate ended in, 0 if not kept
  bool is_new = false;        // the candidate is alone in a cluster of its own
  ModelId kept_as = 0;        // the model now holding the candidate (itself, or a union)
  // Models united during the step (consolidating graph clustering): {union, part, part}.
  struct Merge {
    ModelId merged, first, second;
  };
  std::vector<Merge> merges;
  // Models the candidate wholly included and so replaced (Algorithm 5), with the edge
  // weight between the two (how alike they are, not just how included).
  struct Replacement {
    ModelId candidate, model;
    double similarity;
  };
  std::vector<Replacement> replaced;
  // Discarded candidate (kept false): the model it was wholly included in, if any.
  ModelId discarded_into = 0;
  // Every change the step made to the clusters (graph clustering fills it).
  ClusterChanges changes;
};

// The two learners share this interface, so that evaluations and the server choose one.
class Clusterer {
 public:
  virtual ~Clusterer() = default;
  virtual LearnResult Learn(const Observation& candidate) = 0;
  virtual const ClusterMemory& memory() const = 0;
  virtual ClusterMemory& mutable_memory() = 0;
};

}  // namespace semap

#endif  // SEMAP_CORE_LEARNING_CLASSIFIER_H_
