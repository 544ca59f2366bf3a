#include "core/learning/classifier.h"

#include <algorithm>

namespace semap {

std::vector<ClusterScore> Classify(const GraphOfViews& candidate, const ClusterMemory& memory) {
  std::vector<ClusterScore> result;
  result.reserve(memory.clusters().size());
  for (const auto& [id, cluster] : memory.clusters()) result.push_back({id, cluster.merged.Inclusion(candidate)});
  std::stable_sort(result.begin(), result.end(),
                   [](const ClusterScore& a, const ClusterScore& b) { return a.inclusion > b.inclusion; });
  return result;
}

}  // namespace semap
