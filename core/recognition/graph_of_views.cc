#include "core/recognition/graph_of_views.h"

#include <algorithm>
#include <iterator>
#include <numeric>

namespace semap {

Modality NodeModality(DescriptorType type) { return static_cast<int>(type); }

Modality EdgeModality(DescriptorType a, DescriptorType b) {
  const int low = std::min(static_cast<int>(a), static_cast<int>(b));
  const int high = std::max(static_cast<int>(a), static_cast<int>(b));
  return kDescriptorTypeCount + low * kDescriptorTypeCount + high;
}

ModalityCounts GraphOfViews::CountByModality() const {
  ModalityCounts counts{};
  for (const Word& n : nodes_) ++counts[NodeModality(n.type)];
  for (const WordPair& e : edges_) ++counts[EdgeModality(e.first.type, e.second.type)];
  return counts;
}

int GraphOfViews::ModalitiesNumber(const ModalityCounts& counts) {
  return static_cast<int>(std::count_if(counts.begin(), counts.end(), [](int c) { return c > 0; }));
}

std::vector<std::size_t> GraphOfViews::ComponentSizes() const {
  // Union-find over the nodes, by their rank in the ordered set.
  std::vector<Word> index(nodes_.begin(), nodes_.end());
  auto rank = [&](const Word& w) {
    return static_cast<std::size_t>(std::lower_bound(index.begin(), index.end(), w) - index.begin());
  };
  std::vector<std::size_t> parent(index.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const WordPair& e : edges_) parent[find(rank(e.first))] = find(rank(e.second));
  std::map<std::size_t, std::size_t> sizes;
  for (std::size_t i = 0; i < index.size(); ++i) ++sizes[find(i)];
  for (const WordPair& e : edges_) ++sizes[find(rank(e.first))];
  std::vector<std::size_t> out;
  for (const auto& [root, size] : sizes) out.push_back(size);
  return out;
}

GraphOfViews Intersection(const GraphOfViews& a, const GraphOfViews& b) {
  GraphOfViews out;
  std::set_intersection(a.nodes_.begin(), a.nodes_.end(), b.nodes_.begin(), b.nodes_.end(),
                        std::inserter(out.nodes_, out.nodes_.end()));
  std::set_intersection(a.edges_.begin(), a.edges_.end(), b.edges_.begin(), b.edges_.end(),
                        std::inserter(out.edges_, out.edges_.end()));
  return out;
}

GraphOfViews Union(const GraphOfViews& a, const GraphOfViews& b) {
  GraphOfViews out = a;
  out.nodes_.insert(b.nodes_.begin(), b.nodes_.end());
  out.edges_.insert(b.edges_.begin(), b.edges_.end());
  return out;
}

namespace {

// The size of the intersection of two ordered sets, in one merge pass.
template <typename Set>
std::size_t CommonCount(const Set& a, const Set& b) {
  std::size_t n = 0;
  auto i = a.begin();
  auto j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (*i < *j) {
      ++i;
    } else if (*j < *i) {
      ++j;
    } else {
      ++n;
      ++i;
      ++j;
    }
  }
  return n;
}

}  // namespace

std::size_t IntersectionSize(const GraphOfViews& a, const GraphOfViews& b) {
  return CommonCount(a.nodes(), b.nodes()) + CommonCount(a.edges(), b.edges());
}

void GraphOfViewsBuilder::AddFrame(int sensor, const std::vector<Word>& words) {
  if (words.empty()) return;
  const std::vector<Word>& before = previous_[sensor];
  for (std::size_t i = 0; i < words.size(); ++i) {
    graph_.AddNode(words[i]);
    for (std::size_t j = i + 1; j < words.size(); ++j) graph_.AddEdge(words[i], words[j]);
    for (const Word& w : before) graph_.AddEdge(words[i], w);
  }
  previous_[sensor] = words;
}

}  // namespace semap
