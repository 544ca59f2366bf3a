#ifndef SEMAP_CORE_LEARNING_SEQUENTIAL_CLUSTERER_H_
#define SEMAP_CORE_LEARNING_SEQUENTIAL_CLUSTERER_H_

#include "core/learning/classifier.h"

namespace semap {

// Thesis Algorithm 4, the baseline of Duceux and Filliat 2014: a candidate recognised
// above the threshold joins the best cluster, else it starts a cluster of its own. Hard
// decisions, never revised.
class SequentialClusterer : public Clusterer {
 public:
  struct Options {
    double recognition_threshold = 0.8;  // thesis 6.4.1
  };
  explicit SequentialClusterer(const Options& options) : options_(options) {}

  LearnResult Learn(const Observation& candidate) override;
  const ClusterMemory& memory() const override { return memory_; }
  ClusterMemory& mutable_memory() override { return memory_; }

 private:
  Options options_;
  ClusterMemory memory_;
};

}  // namespace semap

#endif  // SEMAP_CORE_LEARNING_SEQUENTIAL_CLUSTERER_H_
