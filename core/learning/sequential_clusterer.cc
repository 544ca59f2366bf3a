#include "core/learning/sequential_clusterer.h"

namespace semap {

LearnResult SequentialClusterer::Learn(const Observation& candidate) {
  LearnResult result;
  const std::vector<ClusterScore> ranked = Classify(candidate.graph, memory_);
  if (!ranked.empty()) {
    result.recognised = ranked.front().cluster;
    result.score = ranked.front().inclusion;
  }
  result.model = memory_.AddModel(candidate);
  result.kept_as = result.model;
  if (!ranked.empty() && ranked.front().inclusion > options_.recognition_threshold) {
    memory_.AddToCluster(ranked.front().cluster, result.model);
    result.cluster = ranked.front().cluster;
  } else {
    result.cluster = memory_.NewCluster({result.model});
    result.is_new = true;
  }
  return result;
}

}  // namespace semap
