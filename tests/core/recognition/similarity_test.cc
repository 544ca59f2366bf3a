// The similarities of thesis 5.3.3 and 5.3.4, on the thesis's worked examples and on
// small galleries whose answer is known.

#include "core/recognition/similarity.h"

#include <cmath>

#include <gtest/gtest.h>

namespace semap {
namespace {

const DescriptorType kShape = DescriptorType::kTld, kColour = DescriptorType::kColour, kTexture = DescriptorType::kTbgr;

GraphOfViews Nodes(DescriptorType type, int from, int to) {
  GraphOfViews g;
  for (int i = from; i < to; ++i) g.AddNode({type, i});
  return g;
}

TEST(Similarity, TheThesisFifteenTenFiveExample) {
  // A and B each have 15 shape, 10 colour and 5 texture descriptors; they share every
  // shape, half the colours and no texture (thesis 5.3.3).
  const GraphOfViews a = Union(Union(Nodes(kShape, 0, 15), Nodes(kColour, 0, 10)), Nodes(kTexture, 0, 5));
  const GraphOfViews b = Union(Union(Nodes(kShape, 0, 15), Nodes(kColour, 5, 15)), Nodes(kTexture, 100, 105));
  EXPECT_NEAR(PerModalitiesInclusion(a, b), 0.5, 1e-12);
  EXPECT_NEAR(InclusionDegree(a, b), 20.0 / 30.0, 1e-12);
  EXPECT_DOUBLE_EQ(IntersectionSizeSimilarity(a, b), 20.0);
  EXPECT_DOUBLE_EQ(ModalitiesMatch(a, b), 2.0);  // shape and colour
  EXPECT_DOUBLE_EQ(JointModalitiesIntersection(a, b), 40.0);
  EXPECT_NEAR(NormalizedJmi(a, b, 20), 40.0 / (20 * 30), 1e-12);
  EXPECT_NEAR(IntersectionOverUnion(a, b), 20.0 / 40.0, 1e-12);
}

TEST(Similarity, IdenticalModelsScoreTheMaximumOfTheNormalisedMeasures) {
  GraphOfViews g = Nodes(kShape, 0, 4);
  g.AddEdge({kShape, 0}, {kShape, 1});
  EXPECT_DOUBLE_EQ(InclusionDegree(g, g), 1.0);
  EXPECT_DOUBLE_EQ(IntersectionOverUnion(g, g), 1.0);
  EXPECT_DOUBLE_EQ(PerModalitiesInclusion(g, g), 1.0);
  EXPECT_DOUBLE_EQ(MaxComponent(g, g), 3.0);  // the edge and its two nodes
  EXPECT_DOUBLE_EQ(InclusionDegree(g, GraphOfViews{}), 0.0);
  EXPECT_DOUBLE_EQ(InclusionDegree(GraphOfViews{}, g), 0.0);
}

TEST(Similarity, OverlapCoefficientIsOneForAPartWhicheverSideItIsAndFallsWithWhatDiffers) {
  GraphOfViews whole = Nodes(kShape, 0, 30);
  for (int i = 0; i + 1 < 30; ++i) whole.AddEdge({kShape, i}, {kShape, i + 1});
  GraphOfViews part = Nodes(kShape, 10, 15);
  for (int i = 10; i + 1 < 15; ++i) part.AddEdge({kShape, i}, {kShape, i + 1});
  EXPECT_DOUBLE_EQ(OverlapCoefficient(part, whole), 1.0);
  EXPECT_DOUBLE_EQ(OverlapCoefficient(whole, part), 1.0);
  // Intersection over union ranks the same pair low, because the whole is long.
  EXPECT_NEAR(IntersectionOverUnion(part, whole), 9.0 / 59.0, 1e-12);
  // One view of five replaced: 4 of its nodes and 3 of its edges are still in the whole.
  GraphOfViews noisy = Nodes(kShape, 10, 14);
  noisy.AddNode({kShape, 99});
  for (int i = 10; i + 1 < 14; ++i) noisy.AddEdge({kShape, i}, {kShape, i + 1});
  noisy.AddEdge({kShape, 13}, {kShape, 99});
  EXPECT_NEAR(OverlapCoefficient(noisy, whole), 7.0 / 9.0, 1e-12);
  EXPECT_DOUBLE_EQ(OverlapCoefficient(whole, noisy), OverlapCoefficient(noisy, whole));
  EXPECT_DOUBLE_EQ(OverlapCoefficient(part, Nodes(kShape, 50, 60)), 0.0);
  EXPECT_DOUBLE_EQ(OverlapCoefficient(GraphOfViews{}, whole), 0.0);
}

TEST(Similarity, TfIdfWeighsRareElementsOverCommonOnes) {
  // Word 0 is in every model and so weighs nothing; word 1 only in the second.
  const GraphOfViews common = Nodes(kShape, 0, 1);
  const GraphOfViews m0 = Union(common, Nodes(kShape, 10, 13));
  const GraphOfViews m1 = Union(common, Nodes(kShape, 1, 2));
  const GraphOfViews m2 = Union(common, Nodes(kShape, 20, 21));
  const GraphOfViews query = Union(common, Nodes(kShape, 1, 2));
  const std::vector<double> s = MakeGraphSimilarity("tf_idf")->Scores(query, {&m0, &m1, &m2});
  EXPECT_DOUBLE_EQ(s[0], 0.0);
  EXPECT_NEAR(s[1], std::log(3.0), 1e-12);
  EXPECT_DOUBLE_EQ(s[2], 0.0);
}

TEST(Similarity, ModalitiesConsensusIsOneForTheBestMatchInEveryModality) {
  const GraphOfViews query = Union(Nodes(kShape, 0, 4), Nodes(kColour, 0, 4));
  const GraphOfViews best = Union(Nodes(kShape, 0, 3), Nodes(kColour, 0, 3));
  const GraphOfViews shape_only = Nodes(kShape, 0, 2);
  const std::vector<double> s = MakeGraphSimilarity("modalities_consensus")->Scores(query, {&best, &shape_only});
  EXPECT_DOUBLE_EQ(s[0], 1.0);
  // Shape: 2 of the best 3; colour: none; over the gallery's 2 modalities.
  EXPECT_NEAR(s[1], (2.0 / 3.0) / 2.0, 1e-12);
}

TEST(Similarity, EveryNameMakesASimilarityThatFindsTheRightModel) {
  GraphOfViews a = Union(Nodes(kShape, 0, 6), Nodes(kColour, 0, 3));
  a.AddEdge({kShape, 0}, {kColour, 0});
  a.AddEdge({kShape, 1}, {kShape, 2});
  GraphOfViews b = Union(Nodes(kShape, 50, 56), Nodes(kColour, 50, 53));
  b.AddEdge({kShape, 50}, {kColour, 50});
  GraphOfViews query = Union(Nodes(kShape, 0, 4), Nodes(kColour, 0, 2));
  query.AddEdge({kShape, 0}, {kColour, 0});
  query.AddEdge({kShape, 1}, {kShape, 2});
  for (const std::string& name : GraphSimilarityNames()) {
    const std::unique_ptr<GraphSimilarity> similarity = MakeGraphSimilarity(name);
    ASSERT_NE(similarity, nullptr) << name;
    EXPECT_EQ(similarity->name(), name);
    const std::vector<double> scores = similarity->Scores(query, {&b, &a});
    EXPECT_EQ(BestMatch(scores), 1) << name;
    EXPECT_GT(scores[1], scores[0]) << name;
  }
  EXPECT_EQ(MakeGraphSimilarity("no_such_measure"), nullptr);
  EXPECT_EQ(BestMatch({}), -1);
}

}  // namespace
}  // namespace semap
