// Graph-of-views models (thesis 5.3.2): the worked example, the set laws, incremental
// building, and the bag-of-views and view filter they are compared with.

#include "core/recognition/graph_of_views.h"

#include <gtest/gtest.h>

#include "core/recognition/bag_of_views.h"
#include "core/recognition/view_filter.h"

namespace semap {
namespace {

const DescriptorType kShape = DescriptorType::kTld, kColour = DescriptorType::kColour;

GraphOfViews Path(const std::vector<Word>& words) {
  GraphOfViews g;
  for (std::size_t i = 0; i < words.size(); ++i) {
    g.AddNode(words[i]);
    if (i > 0) g.AddEdge(words[i - 1], words[i]);
  }
  return g;
}

TEST(GraphOfViews, CountsTheThesisWorkedExample) {
  // E = ((s,0) - (c,0) - (c,1)), thesis 5.3.3.
  const GraphOfViews e = Path({{kShape, 0}, {kColour, 0}, {kColour, 1}});
  const ModalityCounts n = e.CountByModality();
  EXPECT_EQ(n[NodeModality(kShape)], 1);
  EXPECT_EQ(n[NodeModality(kColour)], 2);
  EXPECT_EQ(n[EdgeModality(kShape, kColour)], 1);
  EXPECT_EQ(n[EdgeModality(kColour, kShape)], 1);  // unordered
  EXPECT_EQ(n[EdgeModality(kColour, kColour)], 1);
  EXPECT_EQ(GraphOfViews::ModalitiesNumber(n), 4);
  EXPECT_EQ(e.size(), 5u);  // |N| + |E| = 3 + 2
}

TEST(GraphOfViews, UnionAndIntersectionObeyTheSetLaws) {
  const GraphOfViews a = Path({{kShape, 0}, {kShape, 1}, {kShape, 2}});
  const GraphOfViews b = Path({{kShape, 1}, {kShape, 2}, {kColour, 7}});
  EXPECT_EQ(Union(a, b), Union(b, a));
  EXPECT_EQ(Intersection(a, b), Intersection(b, a));
  EXPECT_EQ(Union(a, a), a);
  EXPECT_EQ(Intersection(a, a), a);
  EXPECT_EQ(Intersection(a, Union(a, b)), a);  // absorption
  EXPECT_EQ(Union(a, Intersection(a, b)), a);
  EXPECT_EQ(Union(a, b).size(), a.size() + b.size() - IntersectionSize(a, b));
  // The common part: nodes 1 and 2 and the edge between them.
  EXPECT_EQ(IntersectionSize(a, b), 3u);
  EXPECT_EQ(Intersection(a, b).nodes().size(), 2u);
  EXPECT_EQ(Intersection(a, GraphOfViews{}).size(), 0u);
  EXPECT_EQ(Union(a, GraphOfViews{}), a);
}

TEST(GraphOfViews, ComponentsOfADisconnectedGraph) {
  GraphOfViews g = Union(Path({{kShape, 0}, {kShape, 1}, {kShape, 2}}), Path({{kColour, 0}, {kColour, 1}}));
  g.AddNode({kShape, 9});
  std::vector<std::size_t> sizes = g.ComponentSizes();
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{1, 3, 5}));
}

TEST(GraphOfViewsBuilder, JoinsWordsOfOneFrameAndOfConsecutiveFramesOfTheSameSensor) {
  GraphOfViewsBuilder builder;
  builder.AddFrame(0, {{kShape, 0}, {DescriptorType::kSize, 3}});
  builder.AddFrame(1, {{kColour, 5}});  // another sensor: no temporal edge to the laser
  builder.AddFrame(0, {{kShape, 1}, {DescriptorType::kSize, 3}});
  const GraphOfViews& g = builder.graph();
  EXPECT_EQ(g.nodes().size(), 4u);
  EXPECT_TRUE(g.Contains(WordPair::Of({kShape, 0}, {DescriptorType::kSize, 3})));  // same frame
  EXPECT_TRUE(g.Contains(WordPair::Of({kShape, 1}, {DescriptorType::kSize, 3})));  // same frame
  EXPECT_TRUE(g.Contains(WordPair::Of({kShape, 0}, {kShape, 1})));                 // consecutive
  EXPECT_FALSE(g.Contains(WordPair::Of({kColour, 5}, {kShape, 0})));
  EXPECT_FALSE(g.Contains(WordPair::Of({DescriptorType::kSize, 3}, {DescriptorType::kSize, 3})));  // no self-pairs
  // s0-z3 (frame 1), s1-z3 (frame 2, and again to frame 1's z3), s0-s1; z3-s0 again.
  EXPECT_EQ(g.edges().size(), 3u);
}

TEST(BagOfViews, HistogramIntersectionOfNormalisedBags) {
  BagOfViews a, b;
  for (int i = 0; i < 3; ++i) a.Add({kShape, 0});
  a.Add({kShape, 1});
  b.Add({kShape, 0});
  b.Add({kShape, 2});
  // a = (0.75, 0.25, 0), b = (0.5, 0, 0.5): sum of minima 0.5.
  EXPECT_DOUBLE_EQ(HistogramIntersection(a, b), 0.5);
  EXPECT_DOUBLE_EQ(HistogramIntersection(a, a), 1.0);
  EXPECT_DOUBLE_EQ(HistogramIntersection(a, BagOfViews{}), 0.0);
}

TEST(ViewFilter, KeepsAViewOnlyIfItsWordsChangedOrTheObjectMovedTenCentimetres) {
  ViewFilter filter(ViewFilter::Options{});
  const std::vector<Word> w0 = {{kShape, 0}}, w1 = {{kShape, 1}};
  EXPECT_TRUE(filter.Accept(w0, {1.0, 0.0}));
  EXPECT_FALSE(filter.Accept(w0, {1.05, 0.0}));  // same word, 5 cm
  EXPECT_FALSE(filter.Accept(w0, {1.09, 0.0}));  // still within 10 cm of the last kept view
  EXPECT_TRUE(filter.Accept(w0, {1.11, 0.0}));   // moved 11 cm
  EXPECT_TRUE(filter.Accept(w1, {1.11, 0.0}));   // another word
  EXPECT_TRUE(filter.Accept(w0, {1.11, 0.0}));   // a change back counts too
}

}  // namespace
}  // namespace semap
