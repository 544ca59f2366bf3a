#include "core/learning/classifier.h"

#include <algorithm>

namespace semap {

std::vector<ClusterScore> Classify(const GraphOfViews& candidate, const ClusterMemory& memory) {
  std::vector<ClusterScore> result;
  result.reserve(memory.clusters().size());
  const std::map<ClusterId, std::size_t> shared = memory.SharedCounts(candidate);
  const double size = static_cast<double>(candidate.size());
  for (const auto& [id, cluster] : memory.clusters()) {
    auto it = shared.find(id);
    result.push_back({id, it == shared.end() || size == 0.0 ? 0.0 : static_cast<double>(it->second) / size});
  }
  std::stable_sort(result.begin(), result.end(),
                   [](const ClusterScore& a, const ClusterScore& b) { return a.inclusion > b.inclusion; });
  return result;
}

}  // namespace semap
