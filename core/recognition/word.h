#ifndef SEMAP_CORE_RECOGNITION_WORD_H_
#define SEMAP_CORE_RECOGNITION_WORD_H_

#include <compare>
#include <cstdint>
#include <utility>

#include "core/description/descriptor.h"

namespace semap {

// A word of one descriptor type's dictionary: a graph-of-views node (thesis 5.3.2: two
// nodes are equal if and only if they are the same word from the same dictionary).
struct Word {
  DescriptorType type = DescriptorType::kTld;
  int32_t id = 0;
  auto operator<=>(const Word&) const = default;
  // For Abseil's hashed containers: the memories' indexes look a word up for every node of
  // every graph they compare, and a tree's comparisons were most of a learning step.
  template <typename H>
  friend H AbslHashValue(H h, const Word& w) {
    return H::combine(std::move(h), w.type, w.id);
  }
};

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_WORD_H_
