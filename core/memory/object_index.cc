#include "core/memory/object_index.h"

namespace semap {
namespace {

template <typename Key>
void Count(std::map<Key, std::map<ObjectId, int>>& index, const Key& key, ObjectId object, int delta,
           std::map<ObjectId, std::size_t>& sizes) {
  auto found = index.find(key);
  if (delta < 0 && (found == index.end() || !found->second.contains(object))) return;  // never added
  std::map<ObjectId, int>& holders = index[key];
  int& n = holders[object];
  if (n == 0 && delta > 0) ++sizes[object];
  n += delta;
  if (n > 0) return;
  holders.erase(object);
  if (holders.empty()) index.erase(key);
  if (--sizes[object] == 0) sizes.erase(object);
}

}  // namespace

void ObjectIndex::Add(ObjectId object, const GraphOfViews& graph) {
  for (const Word& n : graph.nodes()) Count(words_, n, object, +1, sizes_);
  for (const WordPair& e : graph.edges()) Count(pairs_, e, object, +1, sizes_);
}

void ObjectIndex::Remove(ObjectId object, const GraphOfViews& graph) {
  for (const Word& n : graph.nodes()) Count(words_, n, object, -1, sizes_);
  for (const WordPair& e : graph.edges()) Count(pairs_, e, object, -1, sizes_);
}

std::map<ObjectId, std::size_t> ObjectIndex::Shared(const GraphOfViews& g) const {
  std::map<ObjectId, std::size_t> shared;
  for (const Word& n : g.nodes()) {
    if (auto it = words_.find(n); it != words_.end()) {
      for (const auto& [object, count] : it->second) ++shared[object];
    }
  }
  for (const WordPair& e : g.edges()) {
    if (auto it = pairs_.find(e); it != pairs_.end()) {
      for (const auto& [object, count] : it->second) ++shared[object];
    }
  }
  return shared;
}

std::size_t ObjectIndex::Size(ObjectId object) const {
  auto it = sizes_.find(object);
  return it == sizes_.end() ? 0 : it->second;
}

}  // namespace semap
