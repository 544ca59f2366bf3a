#ifndef SEMAP_CORE_RECOGNITION_GRAPH_OF_VIEWS_H_
#define SEMAP_CORE_RECOGNITION_GRAPH_OF_VIEWS_H_

#include <array>
#include <compare>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "core/recognition/word.h"

namespace semap {

// An unordered pair of words, kept with first <= second (thesis 5.3.2: "two edges are
// equal if they contain the same two nodes").
struct WordPair {
  Word first, second;
  static WordPair Of(const Word& a, const Word& b) { return a <= b ? WordPair{a, b} : WordPair{b, a}; }
  auto operator<=>(const WordPair&) const = default;
  template <typename H>
  friend H AbslHashValue(H h, const WordPair& e) {
    return H::combine(std::move(h), e.first, e.second);
  }
};

// A modality (thesis 5.3.3): a node's descriptor type, or an edge's unordered pair of
// types ("s - c"). Numbered so that per-modality counts fit a fixed array.
using Modality = int;
inline constexpr int kModalityCount = kDescriptorTypeCount + kDescriptorTypeCount * kDescriptorTypeCount;
Modality NodeModality(DescriptorType type);
Modality EdgeModality(DescriptorType a, DescriptorType b);
using ModalityCounts = std::array<int, kModalityCount>;

// The graph-of-views model of thesis 5.3: the words seen of an object (nodes) and which
// were seen together or one after the other (edges). Node and edge multiplicities are not
// kept: the model is a set, so that partial models of one object merge by union.
class GraphOfViews {
 public:
  bool AddNode(const Word& w) { return nodes_.insert(w).second; }
  // Self-pairs are not edges: a word seen again in the next frame adds nothing.
  bool AddEdge(const Word& a, const Word& b) { return !(a == b) && edges_.insert(WordPair::Of(a, b)).second; }

  const std::set<Word>& nodes() const { return nodes_; }
  const std::set<WordPair>& edges() const { return edges_; }
  // |I| = |N_I| + |E_I|
  std::size_t size() const { return nodes_.size() + edges_.size(); }
  bool empty() const { return nodes_.empty(); }

  bool Contains(const Word& w) const { return nodes_.contains(w); }
  bool Contains(const WordPair& e) const { return edges_.contains(e); }

  // number_of(t, G) for every modality t, and modalities_number(G): how many are non-zero.
  ModalityCounts CountByModality() const;
  static int ModalitiesNumber(const ModalityCounts& counts);

  // The connected components of the graph, each as its size |N_C| + |E_C|.
  std::vector<std::size_t> ComponentSizes() const;

  friend GraphOfViews Intersection(const GraphOfViews& a, const GraphOfViews& b);
  friend GraphOfViews Union(const GraphOfViews& a, const GraphOfViews& b);
  bool operator==(const GraphOfViews&) const = default;

 private:
  std::set<Word> nodes_;
  std::set<WordPair> edges_;
};

GraphOfViews Intersection(const GraphOfViews& a, const GraphOfViews& b);
GraphOfViews Union(const GraphOfViews& a, const GraphOfViews& b);
// |I n J| without building it.
std::size_t IntersectionSize(const GraphOfViews& a, const GraphOfViews& b);

// Grows a graph-of-views as a track grows (thesis 5.3.1): each frame's words become
// nodes; words of the same frame of one sensor are joined, and each is joined to the
// words of that sensor's previous frame (the temporal relation).
class GraphOfViewsBuilder {
 public:
  void AddFrame(int sensor, const std::vector<Word>& words);
  const GraphOfViews& graph() const { return graph_; }

 private:
  GraphOfViews graph_;
  std::map<int, std::vector<Word>> previous_;  // by sensor
};

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_GRAPH_OF_VIEWS_H_
