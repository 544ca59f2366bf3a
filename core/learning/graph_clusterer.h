#ifndef SEMAP_CORE_LEARNING_GRAPH_CLUSTERER_H_
#define SEMAP_CORE_LEARNING_GRAPH_CLUSTERER_H_

#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/learning/classifier.h"
#include "core/recognition/similarity.h"

namespace semap {

// Thesis 6.3.3, Algorithm 8 with Algorithms 5 to 9: a graph of strong similarities between
// the models kept, whose connected components are the clusters. Each candidate is compared
// with the models of the k most similar clusters and with every singleton; edges are kept
// to the best few per model, clusters above the size limit are cut at their weakest edges
// until every part fits, and the shortest singletons are dropped past their limit. Soft
// decisions: a later model can merge two clusters or take a model from one.
class GraphClusterer : public Clusterer {
 public:
  struct Options {
    double low_similarity_threshold = 0.01;  // below: no edge; best score below: a singleton
    double high_inclusion_threshold = 0.95;  // above: "near 1", and a model wholly included
    std::size_t max_models_per_cluster = 5;
    std::size_t max_edges_per_model = 4;     // max_models_per_cluster - 1, thesis 6.3.3
    std::size_t compared_clusters = 2;       // k
    std::size_t max_singletons = 30;
    // The edge weight. The thesis does not say which similarity weighs the edges
    // (DESIGN.md); a symmetric one suits an undirected graph.
    std::string similarity = "intersection_over_union";
    SimilarityOptions similarity_options;
    // false: the thesis's Algorithm 6 as written, which cuts an oversized cluster at its
    // weakest edges. true: ours, which first merges (unites) the two most similar models
    // of the cluster while their similarity is at least `consolidate_min_similarity`, and
    // cuts only what is left over. See docs/results.md for why: with partial models each
    // under a third of an object, the literal version keeps several clusters per object
    // and its memory keeps growing.
    bool consolidate = false;
    double consolidate_min_similarity = 0.5;  // chosen with the overlap coefficient

    // Our consolidating variant as chosen on the simulation of 6.4.2: edges weighed by the
    // overlap coefficient, so that a partial model wholly inside a grown union stays
    // strongly linked to it, and two models united once they overlap by half. Every other
    // option is the thesis's. It reaches the thesis's result in world 1, and no other rule
    // we measured keeps that while corrupting less in the other four (docs/results.md).
    static Options Consolidating() {
      Options o;
      o.consolidate = true;
      o.similarity = "overlap_coefficient";
      return o;
    }
  };

  explicit GraphClusterer(const Options& options);

  LearnResult Learn(const Observation& candidate) override;

  // Names as constraints (thesis 6.5's semi-supervised direction): `class_of` gives a
  // model's class (its object's name, or empty), and no edge is made between models of
  // two different non-empty classes, nor through a candidate to both. Unset: none.
  void SetModelClasses(std::function<std::string(ModelId)> class_of) { class_of_ = std::move(class_of); }
  // Pairs of models known to be of two things (refining with hindsight found their objects
  // seen in two places at once, core/memory/refinement.h): never linked. Unset: none.
  void SetHeldApart(std::function<bool(ModelId, ModelId)> held_apart) { held_apart_ = std::move(held_apart); }
  // After names change: removes every edge between models of two different classes, and
  // in a cluster that unnamed models still hold two classes in, the links between the
  // parts nearest each class (CutBetweenClasses); re-clusters what that separates, so
  // that no cluster holds two names. The result has only `changes` (and kept false).
  LearnResult SeparateClasses();
  // Removes every edge MayLink forbids (names, models held apart) and re-clusters what
  // that separates; returns how many edges went.
  std::size_t CutForbiddenLinks();
  // The same for the edges of these models only.
  std::size_t CutForbiddenLinksOf(const std::set<ModelId>& models);
  const ClusterMemory& memory() const override { return memory_; }
  ClusterMemory& mutable_memory() override { return memory_; }
  const Options& options() const { return options_; }

  // The steps of Algorithm 8, public so that each can be checked on the thesis's figures.
  // Algorithm 5: links model g (already in memory) to the compared models it is similar
  // to, discarding g (returns false) when it is wholly included in one of them, or a
  // compared model wholly included in g. Every model whose edges changed is added to
  // `touched`. `compared` is a copy: the models it names may leave memory meanwhile.
  bool UpdateSimilarityGraph(ModelId g, std::set<ModelId> compared, std::set<ModelId>& touched);
  // Algorithm 5's FILTER_EDGES: drops the model's weakest edges down to the limit.
  void FilterEdges(ModelId m, std::set<ModelId>& touched);
  // Algorithm 6 on each given cluster: cut the weakest edge of a cluster over the limit
  // and recompute, until every part fits.
  void ReduceClusters(const std::vector<ClusterId>& clusters);
  // Algorithm 7: drops the shortest singletons past their limit.
  void ReduceSingletons();
  // Unites models a and b of one cluster into one model (which takes their cluster and
  // the links either had); returns its id.
  ModelId MergeModels(ModelId a, ModelId b, std::set<ModelId>& touched);
  // Takes a model apart (refining with hindsight): `groups` lists which of its parts
  // (PartsOf, by index) go together, every part in one group. Each group becomes a model of
  // its own (one part as it was learned, several united again) in the model's cluster,
  // linked to the model's neighbours as a union is, and the model goes; clusters are
  // recomputed. Returns the groups' models in order; INVALID_ARGUMENT for an unknown model
  // or groups that do not cover its parts once each.
  absl::StatusOr<std::vector<ModelId>> SplitModel(ModelId model, const std::vector<std::vector<std::size_t>>& groups);

 private:
  double Similarity(ModelId a, ModelId b) const;
  void CutForbiddenLinks(std::set<ModelId>& touched);
  // ReduceClusters, uniting models first only if `unite`.
  void ReduceClusters(const std::vector<ClusterId>& clusters, bool unite);
  // In one connected set of models holding two classes or more: gives every unnamed model
  // the class it is most strongly linked to and cuts the links between classes.
  void CutBetweenClasses(const std::set<ModelId>& component, std::set<ModelId>& touched);
  std::string ClassOf(ModelId m) const;
  // Whether a and b may be linked under the name constraints; linking the candidate to a
  // named model gives the candidate that name for the rest of the step.
  bool MayLink(ModelId a, ModelId b) const;
  void NoteLink(ModelId a, ModelId b);
  // The compared models in the order the candidate is linked to them, with their
  // similarity to it when the ordering needed it.
  struct Compared {
    ModelId model;
    std::optional<double> similarity;
  };
  std::vector<Compared> CompareOrder(ModelId g, const std::set<ModelId>& compared) const;
  // Gives model `to` the links `gone` had (a discard), where the names allow.
  void MoveLinks(const std::map<ModelId, double>& links, ModelId to, ModelId gone);
  double Inclusion(ModelId a, ModelId b) const;  // of a in b

  Options options_;
  std::unique_ptr<GraphSimilarity> similarity_;
  ClusterMemory memory_;
  std::vector<LearnResult::Merge> merges_;  // of the current step
  ModelId discarded_into_ = 0;              // of the current step
  std::vector<LearnResult::Replacement> replaced_;  // of the current step
  std::function<std::string(ModelId)> class_of_;
  std::function<bool(ModelId, ModelId)> held_apart_;
  ModelId candidate_ = 0;                   // of the current step
  std::string candidate_class_;             // the name the candidate took by linking
};

}  // namespace semap

#endif  // SEMAP_CORE_LEARNING_GRAPH_CLUSTERER_H_
