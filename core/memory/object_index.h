#ifndef SEMAP_CORE_MEMORY_OBJECT_INDEX_H_
#define SEMAP_CORE_MEMORY_OBJECT_INDEX_H_

#include <cstddef>
#include <map>

#include "absl/container/flat_hash_map.h"

#include "core/memory/object.h"
#include "core/recognition/graph_of_views.h"

namespace semap {

// Which objects hold each word and word pair, over all the models they own, and how many
// distinct ones each holds: the union of an object's graphs-of-views, kept as models come
// and go, so that a new observation is compared with whole objects.
class ObjectIndex {
 public:
  void Add(ObjectId object, const GraphOfViews& graph);
  void Remove(ObjectId object, const GraphOfViews& graph);
  // For each object sharing anything with g: how many of g's nodes and edges it holds.
  std::map<ObjectId, std::size_t> Shared(const GraphOfViews& g) const;
  // |N| + |E| of the object's union.
  std::size_t Size(ObjectId object) const;
  // The same for the nodes (words) of one descriptor type alone.
  std::map<ObjectId, std::size_t> SharedWords(const GraphOfViews& g, DescriptorType type) const;
  std::size_t Words(ObjectId object, DescriptorType type) const;

  // Two indexes hold the same counts (the object memory's invariant check).
  bool operator==(const ObjectIndex&) const = default;

 private:
  // Looked up for every node and edge of every graph compared, never walked in order.
  absl::flat_hash_map<Word, std::map<ObjectId, int>> words_;
  absl::flat_hash_map<WordPair, std::map<ObjectId, int>> pairs_;
  std::map<ObjectId, std::size_t> sizes_;
  std::map<std::pair<ObjectId, DescriptorType>, std::size_t> words_of_type_;
};

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_OBJECT_INDEX_H_
