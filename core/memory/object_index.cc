#include "core/memory/object_index.h"

namespace semap {
namespace {

// Counts one more (or one fewer) holding of `key` by `object`; returns +1 when the object
// now holds a key it did not, -1 when it no longer holds one, else 0.
template <typename Key>
int Count(absl::flat_hash_map<Key, std::map<ObjectId, int>>& index, const Key& key, ObjectId object, int delta,
          std::map<ObjectId, std::size_t>& sizes) {
  auto found = index.find(key);
  if (delta < 0 && (found == index.end() || !found->second.contains(object))) return 0;  // never added
  std::map<ObjectId, int>& holders = index[key];
  int& n = holders[object];
  const bool fresh = n == 0 && delta > 0;
  if (fresh) ++sizes[object];
  n += delta;
  if (n > 0) return fresh ? 1 : 0;
  holders.erase(object);
  if (holders.empty()) index.erase(key);
  if (--sizes[object] == 0) sizes.erase(object);
  return -1;
}

void CountOfType(std::map<std::pair<ObjectId, DescriptorType>, std::size_t>& counts, ObjectId object,
                 DescriptorType type, int change) {
  if (change == 0) return;
  std::size_t& n = counts[{object, type}];
  n += change;
  if (n == 0) counts.erase({object, type});
}

// Adds one to `shared` for each object holding each key `keep` accepts.
template <typename Key, typename Keys, typename Keep>
void CountHolders(const absl::flat_hash_map<Key, std::map<ObjectId, int>>& index, const Keys& keys, Keep keep,
                  std::map<ObjectId, std::size_t>& shared) {
  for (const Key& key : keys) {
    if (!keep(key)) continue;
    if (auto it = index.find(key); it != index.end()) {
      for (const auto& [object, count] : it->second) ++shared[object];
    }
  }
}

}  // namespace

void ObjectIndex::Add(ObjectId object, const GraphOfViews& graph) {
  for (const Word& n : graph.nodes()) CountOfType(words_of_type_, object, n.type, Count(words_, n, object, +1, sizes_));
  for (const WordPair& e : graph.edges()) Count(pairs_, e, object, +1, sizes_);
}

void ObjectIndex::Remove(ObjectId object, const GraphOfViews& graph) {
  for (const Word& n : graph.nodes()) CountOfType(words_of_type_, object, n.type, Count(words_, n, object, -1, sizes_));
  for (const WordPair& e : graph.edges()) Count(pairs_, e, object, -1, sizes_);
}

std::map<ObjectId, std::size_t> ObjectIndex::Shared(const GraphOfViews& g) const {
  std::map<ObjectId, std::size_t> shared;
  CountHolders(words_, g.nodes(), [](const Word&) { return true; }, shared);
  CountHolders(pairs_, g.edges(), [](const WordPair&) { return true; }, shared);
  return shared;
}

std::map<ObjectId, std::size_t> ObjectIndex::SharedWords(const GraphOfViews& g, DescriptorType type) const {
  std::map<ObjectId, std::size_t> shared;
  CountHolders(words_, g.nodes(), [type](const Word& w) { return w.type == type; }, shared);
  return shared;
}

std::size_t ObjectIndex::Words(ObjectId object, DescriptorType type) const {
  auto it = words_of_type_.find({object, type});
  return it == words_of_type_.end() ? 0 : it->second;
}

std::size_t ObjectIndex::Size(ObjectId object) const {
  auto it = sizes_.find(object);
  return it == sizes_.end() ? 0 : it->second;
}

}  // namespace semap
