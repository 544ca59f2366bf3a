#ifndef SEMAP_CORE_RECOGNITION_WORD_H_
#define SEMAP_CORE_RECOGNITION_WORD_H_

#include <compare>
#include <cstdint>

#include "core/description/descriptor.h"

namespace semap {

// A word of one descriptor type's dictionary: a graph-of-views node (thesis 5.3.2: two
// nodes are equal if and only if they are the same word from the same dictionary).
struct Word {
  DescriptorType type = DescriptorType::kTld;
  int32_t id = 0;
  auto operator<=>(const Word&) const = default;
};

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_WORD_H_
