#ifndef SEMAP_CORE_LEARNING_MERGED_MODEL_H_
#define SEMAP_CORE_LEARNING_MERGED_MODEL_H_

#include "absl/container/flat_hash_map.h"

#include "core/recognition/graph_of_views.h"

namespace semap {

// The union of a cluster's models (thesis 6.2: the classifier compares a candidate with
// "the union of all m_i of c_j"), kept with a count per element so that a model can
// leave the cluster without the union being rebuilt from the others.
class MergedModel {
 public:
  void Add(const GraphOfViews& model);
  void Remove(const GraphOfViews& model);  // a model that was added

  // |g n U| / |g|, thesis equation 6.2.
  double Inclusion(const GraphOfViews& g) const;
  GraphOfViews ToGraph() const;
  bool Contains(const Word& n) const { return nodes_.contains(n); }
  bool Contains(const WordPair& e) const { return edges_.contains(e); }
  // In no particular order.
  const absl::flat_hash_map<Word, int>& node_counts() const { return nodes_; }
  const absl::flat_hash_map<WordPair, int>& edge_counts() const { return edges_; }
  std::size_t size() const { return nodes_.size() + edges_.size(); }
  bool operator==(const MergedModel&) const = default;

 private:
  absl::flat_hash_map<Word, int> nodes_;
  absl::flat_hash_map<WordPair, int> edges_;
};

}  // namespace semap

#endif  // SEMAP_CORE_LEARNING_MERGED_MODEL_H_
