#ifndef SEMAP_CORE_LEARNING_CLUSTER_MEMORY_H_
#define SEMAP_CORE_LEARNING_CLUSTER_MEMORY_H_

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "core/geometry/standing.h"
#include "core/learning/merged_model.h"
#include "core/recognition/graph_of_views.h"

namespace semap {

using ModelId = uint64_t;
using ClusterId = uint64_t;

// A partial model of an object as the learner receives it: a track's graph-of-views and
// how much was observed (thesis 6.3.3 ranks singletons by "the length of sequence
// originally observed").
struct Observation {
  GraphOfViews graph;
  double length = 0.0;
  // Where it came from, when the server learns it (kept, not used by the learners).
  std::string session_id;
  uint64_t track_id = 0;
  double started_at = 0.0, ended_at = 0.0;
  // Where its track's footprint lay (map frame), the server's clock when it was learned,
  // and the sides it was seen from (view_coverage.h): what refining with hindsight weighs
  // (core/memory/refinement.h). `placed` false: not known.
  bool placed = false;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double learned_at = 0.0;
  uint32_t seen_from = 0;
  Standing standing;  // its heights and support, where a camera saw it
  // A union's parts (GraphClusterer::MergeModels), each the observation as it was learned,
  // so that the union can be taken apart again; empty for an observation as learned.
  std::vector<Observation> parts;
};

// The observations a model is made of: its parts, or itself when it is one as learned.
std::vector<Observation> PartsOf(const Observation& model);

struct Cluster {
  std::set<ModelId> members;
  MergedModel merged;  // the union of the members' graphs, kept current
};

// How one cluster changed during a learning step, as the object memory needs to know it.
struct ClusterChange {
  enum class Kind {
    kKept,        // it existed before and still does (its members may have changed)
    kNew,         // made of models that were in no cluster before (a new candidate)
    kSplitFrom,   // made of models that were in cluster `from` before
    kRemoved,     // gone, its models dropped
    kMergedInto,  // gone, most of its models now in cluster `into`
  };
  ClusterId cluster = 0;
  Kind kind = Kind::kKept;
  ClusterId from = 0;         // kSplitFrom
  ClusterId into = 0;         // kMergedInto
  bool cut_for_size = false;  // kSplitFrom: cut off to keep clusters within their size limit
};

// Everything a learning step changed in the clusters, and the models it dropped.
struct ClusterChanges {
  std::vector<ClusterChange> clusters;
  std::vector<ModelId> removed_models;  // existed before the step and are gone
};

// The learner's memory (thesis 6.3): the models kept, the weighted similarity edges
// between them, and the clusters (the learned objects), each with its merged model. Both
// clusterers work on it; storage persists it. Ids are never reused.
class ClusterMemory {
 public:
  ModelId AddModel(Observation observation);
  // Removes the model, its edges and its membership (its cluster's merged model is
  // updated; a cluster left empty is removed).
  void RemoveModel(ModelId id);
  const Observation& model(ModelId id) const { return models_.at(id); }
  // Makes `from`'s parts parts of model `into` too (its graph is not changed): a model that
  // replaced one it wholly includes keeps what it replaced, to be taken apart later.
  void AbsorbParts(ModelId into, const Observation& from);
  bool HasModel(ModelId id) const { return models_.contains(id); }
  const std::map<ModelId, Observation>& models() const { return models_; }

  void SetEdge(ModelId a, ModelId b, double weight);
  void RemoveEdge(ModelId a, ModelId b);
  // The model's edges: neighbour -> weight (empty for none).
  const std::map<ModelId, double>& Edges(ModelId id) const;
  std::size_t EdgeCount() const;

  const std::map<ClusterId, Cluster>& clusters() const { return clusters_; }
  // The cluster of a model, or 0.
  ClusterId ClusterOf(ModelId id) const;
  ClusterId NewCluster(const std::set<ModelId>& members);
  void AddToCluster(ClusterId cluster, ModelId model);
  // Replaces the membership of `cluster` (kept id) by `members`, updating its merged model
  // by the difference only.
  void SetMembers(ClusterId cluster, const std::set<ModelId>& members);
  void RemoveCluster(ClusterId cluster);  // the cluster, not its models

  // Thesis Algorithm 9: the connected components of the similarity graph that hold the
  // given models, each followed as far as its edges go.
  std::vector<std::set<ModelId>> Components(const std::set<ModelId>& seeds) const;

  // Makes the clusters of the given models (and of every model their old clusters held)
  // the connected components again, after edges or models changed. A component keeps the
  // id of the old cluster it shares the most models with (the oldest on ties), so that a
  // learned object keeps its id; the rest get new ids. Returns the resulting clusters.
  std::vector<ClusterId> Recluster(const std::set<ModelId>& touched);

  // For restoring from storage: models, edges and clusters as they were, and the ids to
  // continue from.
  absl::Status RestoreModel(ModelId id, Observation observation);
  absl::Status RestoreCluster(ClusterId id, const std::set<ModelId>& members);
  void RestoreNextIds(ModelId next_model, ClusterId next_cluster);
  ModelId next_model_id() const { return next_model_; }
  ClusterId next_cluster_id() const { return next_cluster_; }

  // For each cluster sharing any element with g, how many of g's nodes and edges its
  // merged model holds: the numerator of the inclusion (6.2), from an index of which
  // clusters hold each word and word pair, so that clusters sharing nothing cost nothing.
  std::map<ClusterId, std::size_t> SharedCounts(const GraphOfViews& g) const;

  bool operator==(const ClusterMemory& other) const;

  // The change journal of one learning step: BeginStep starts it, TakeChanges ends it and
  // says what changed since. While `cutting` is set, new clusters count as cut for size.
  void BeginStep();
  void SetCutting(bool cutting) { journal_.cutting = cutting; }
  ClusterChanges TakeChanges();

 private:
  // Records a cluster's membership before its first change in the step.
  void Touch(ClusterId cluster, bool created = false);
  // Every change to a cluster's merged model goes through these, to keep the index.
  void AddToMerged(ClusterId cluster, const GraphOfViews& graph);
  void RemoveFromMerged(ClusterId cluster, const GraphOfViews& graph);
  void EraseCluster(ClusterId cluster);
  // Recluster's steps. The components of the touched models, closed over the old clusters
  // their models were in, and those old clusters.
  std::vector<std::set<ModelId>> InvolvedComponents(const std::set<ModelId>& touched,
                                                    std::set<ClusterId>& old) const;
  // The old id each component keeps (0: a new cluster), biggest components choosing first.
  using Assignment = std::vector<std::pair<ClusterId, const std::set<ModelId>*>>;
  Assignment AssignIds(std::vector<std::set<ModelId>>& components) const;
  // Removes the old clusters no component kept and sets every component's members.
  std::vector<ClusterId> ApplyAssignment(const Assignment& assigned, const std::set<ClusterId>& old);

  std::map<ModelId, Observation> models_;
  std::map<ModelId, std::map<ModelId, double>> edges_;  // symmetric
  std::map<ClusterId, Cluster> clusters_;
  std::map<ModelId, ClusterId> cluster_of_;
  // Which merged models hold a word, and a word pair: looked up, never walked in order.
  absl::flat_hash_map<Word, std::set<ClusterId>> node_index_;
  absl::flat_hash_map<WordPair, std::set<ClusterId>> edge_index_;
  ModelId next_model_ = 1;
  ClusterId next_cluster_ = 1;
  struct Journal {
    bool open = false;
    bool cutting = false;
    std::map<ClusterId, std::set<ModelId>> before;  // first-touch membership
    std::set<ClusterId> created, created_by_cut;
    std::set<ModelId> models_at_start_removed;
    ModelId first_new_model = 0;  // models from here on were added in the step
  } journal_;
};

}  // namespace semap

#endif  // SEMAP_CORE_LEARNING_CLUSTER_MEMORY_H_
