#ifndef SEMAP_EVAL_RECOGNITION_EXPERIMENTS_H_
#define SEMAP_EVAL_RECOGNITION_EXPERIMENTS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "eval/described_runs.h"
#include "eval/experiment_output.h"

namespace semap::eval {

struct RecognitionOptions {
  int trials = 10;  // random dictionaries and splits; the thesis averages over ten
  uint64_t seed = 1;
  // (f): how a test model is compared with the gallery (core/recognition/similarity.h).
  std::string modality_similarity = "intersection_size";
};

// The thesis's laser recognition experiments, on simulated runs described beforehand.
// Spiral runs must be described with PPLD and TLD, approach runs with TLD and size.

// (a) Table 4.1: complete models (whole spirals), one training model per object, bag of
// views compared by histogram intersection, over the dictionary thresholds.
ExperimentOutput ThresholdExperiment(const std::vector<DescribedRun>& spiral, const RecognitionOptions& options);
// (b) Figure 4.7: recognition against the length of the trajectory a test model comes
// from, top-1 and top-3.
ExperimentOutput TrajectoryLengthExperiment(const std::vector<DescribedRun>& spiral, const RecognitionOptions& options);
// (c) Tables 5.3 and 5.4: bag-of-views against graph-of-views, nodes only and edges only,
// with TLD alone and with TLD and size at coarse and precise dictionaries.
ExperimentOutput ModelExperiment(const std::vector<DescribedRun>& approach, const RecognitionOptions& options);
// (d) Table 5.6: every similarity function, precise dictionaries.
ExperimentOutput SimilarityExperiment(const std::vector<DescribedRun>& approach, const RecognitionOptions& options);
// (e) Table 5.7: 1 to 5 labelled models per object, merged by union or kept apart.
ExperimentOutput MergingExperiment(const std::vector<DescribedRun>& approach, const RecognitionOptions& options);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_RECOGNITION_EXPERIMENTS_H_
