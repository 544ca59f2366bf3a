// The index of what each object's models hold (core/memory/object_index.h): words and
// word pairs counted once per object however many of its models hold them, and the
// words of one descriptor type alone, as models come and go.

#include "core/memory/object_index.h"

#include <gtest/gtest.h>

namespace semap {
namespace {

GraphOfViews Graph(std::initializer_list<Word> words) {
  GraphOfViews g;
  for (const Word& w : words) g.AddNode(w);
  return g;
}

constexpr Word kTld1{DescriptorType::kTld, 1}, kTld2{DescriptorType::kTld, 2};
constexpr Word kRed{DescriptorType::kColour, 1}, kGrey{DescriptorType::kColour, 2};

TEST(ObjectIndex, CountsEachWordOnceAnObjectHoldsItWhateverItsModels) {
  ObjectIndex index;
  const GraphOfViews front = Graph({kTld1, kRed}), back = Graph({kTld2, kRed, kGrey});
  index.Add(7, front);
  index.Add(7, back);
  EXPECT_EQ(index.Size(7), 4u) << "tld 1 and 2, red and grey";
  EXPECT_EQ(index.Words(7, DescriptorType::kColour), 2u);
  EXPECT_EQ(index.Words(7, DescriptorType::kTld), 2u);
  EXPECT_EQ(index.Words(7, DescriptorType::kSize), 0u);

  const GraphOfViews seen = Graph({kTld1, kTld2, kRed});
  EXPECT_EQ(index.Shared(seen).at(7), 3u);
  EXPECT_EQ(index.SharedWords(seen, DescriptorType::kColour).at(7), 1u);
  EXPECT_FALSE(index.SharedWords(seen, DescriptorType::kSize).contains(7));

  index.Remove(7, back);
  EXPECT_EQ(index.Words(7, DescriptorType::kColour), 1u) << "red is still held by the front";
  EXPECT_EQ(index.SharedWords(seen, DescriptorType::kColour).at(7), 1u);
  index.Remove(7, front);
  EXPECT_EQ(index.Size(7), 0u);
  EXPECT_EQ(index.Words(7, DescriptorType::kColour), 0u);
  EXPECT_TRUE(index.SharedWords(seen, DescriptorType::kColour).empty());
  index.Remove(7, front);  // a second removal of what is gone changes nothing
  EXPECT_EQ(index.Words(7, DescriptorType::kTld), 0u);
}

}  // namespace
}  // namespace semap
