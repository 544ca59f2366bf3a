#include "core/learning/merged_model.h"

namespace semap {
namespace {

template <typename Key>
void Decrement(absl::flat_hash_map<Key, int>& counts, const Key& key) {
  auto it = counts.find(key);
  if (it == counts.end()) return;
  if (--it->second == 0) counts.erase(it);
}

}  // namespace

void MergedModel::Add(const GraphOfViews& model) {
  for (const Word& n : model.nodes()) ++nodes_[n];
  for (const WordPair& e : model.edges()) ++edges_[e];
}

void MergedModel::Remove(const GraphOfViews& model) {
  for (const Word& n : model.nodes()) Decrement(nodes_, n);
  for (const WordPair& e : model.edges()) Decrement(edges_, e);
}

double MergedModel::Inclusion(const GraphOfViews& g) const {
  if (g.size() == 0) return 0.0;
  std::size_t common = 0;
  for (const Word& n : g.nodes()) common += nodes_.contains(n);
  for (const WordPair& e : g.edges()) common += edges_.contains(e);
  return static_cast<double>(common) / static_cast<double>(g.size());
}

GraphOfViews MergedModel::ToGraph() const {
  GraphOfViews g;
  for (const auto& [n, count] : nodes_) g.AddNode(n);
  for (const auto& [e, count] : edges_) g.AddEdge(e.first, e.second);
  return g;
}

}  // namespace semap
