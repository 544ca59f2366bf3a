// The on-line dictionary, thesis Algorithm 2.

#include "core/recognition/online_dictionary.h"

#include <random>

#include <gtest/gtest.h>

namespace semap {
namespace {

OnlineDictionary Dictionary(double threshold) { return OnlineDictionary({DescriptorType::kTld, threshold}); }

TEST(OnlineDictionary, GivesTheNearestWordWithinTheThresholdOrANewWord) {
  OnlineDictionary d = Dictionary(0.2);
  EXPECT_EQ(d.Learn({1, 0, 0, 0}), 0);
  EXPECT_EQ(d.Learn({0, 0, 0, 1}), 1);       // chi-square 1 from word 0: a new word
  EXPECT_EQ(d.Learn({0.9, 0.1, 0, 0}), 0);   // about 0.05 from word 0
  EXPECT_EQ(d.size(), 2u);
  EXPECT_EQ(d.Learn({0.5, 0, 0, 0.5}), 2);   // 0.33 from both: too far from either
  // Within the threshold of words 0 and 2 (0.16 and 0.03): the nearest, not the first.
  EXPECT_EQ(d.Learn({0.6, 0, 0, 0.4}), 2);
  EXPECT_EQ(d.Find({0.95, 0.05, 0, 0}), std::optional<int32_t>(0));
  EXPECT_EQ(d.Find({0, 1, 0, 0}), std::nullopt);
  EXPECT_EQ(d.size(), 3u);  // Find does not learn
}

TEST(OnlineDictionary, SizeWordsUseTheAbsoluteDifference) {
  OnlineDictionary d({DescriptorType::kSize, 0.01});
  EXPECT_EQ(d.Learn({0.40f}), 0);
  EXPECT_EQ(d.Learn({0.405f}), 0);
  EXPECT_EQ(d.Learn({0.42f}), 1);
}

TEST(OnlineDictionary, RestoresWordsInOrderAndRefusesGaps) {
  OnlineDictionary d = Dictionary(0.1);
  ASSERT_TRUE(d.Restore(0, {1, 0}).ok());
  ASSERT_TRUE(d.Restore(1, {0, 1}).ok());
  EXPECT_EQ(d.first_unstored(), 2);
  EXPECT_EQ(d.Restore(5, {0, 1}).code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(d.Restore(2, {0, 1, 0}).code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(d.Learn({0.98f, 0.02f}), 0);
  EXPECT_EQ(d.Learn({0.5f, 0.5f}), 2);
  EXPECT_EQ(d.first_unstored(), 2);
  d.MarkStored();
  EXPECT_EQ(d.first_unstored(), 3);
}

TEST(OnlineDictionary, AgreesWithAPlainNearestNeighbourSearch) {
  // The early-abandoning scan must find exactly the word a full scan would.
  std::mt19937_64 rng(7);
  std::gamma_distribution<float> gamma(0.3f, 1.0f);
  auto random_histogram = [&] {
    std::vector<float> h(180);
    float sum = 0;
    for (float& v : h) sum += v = gamma(rng);
    for (float& v : h) v /= sum;
    return h;
  };
  OnlineDictionary d = Dictionary(0.6);
  std::vector<std::vector<float>> words;
  for (int i = 0; i < 300; ++i) {
    const std::vector<float> h = random_histogram();
    double best = 0.6;
    auto expected = static_cast<int32_t>(words.size());  // a new word unless one is near
    for (std::size_t w = 0; w < words.size(); ++w) {
      const double dist = SymmetricChiSquare(h, words[w]);
      if (dist < best) {
        best = dist;
        expected = static_cast<int32_t>(w);
      }
    }
    const int32_t id = d.Learn(h);
    if (id == static_cast<int32_t>(words.size())) words.push_back(h);
    EXPECT_EQ(id, expected);
  }
  EXPECT_GT(d.size(), 10u);
}

}  // namespace
}  // namespace semap
