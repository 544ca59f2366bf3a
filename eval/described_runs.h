#ifndef SEMAP_EVAL_DESCRIBED_RUNS_H_
#define SEMAP_EVAL_DESCRIBED_RUNS_H_

#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/description/descriptor.h"
#include "core/recognition/bag_of_views.h"
#include "core/recognition/graph_of_views.h"
#include "core/recognition/online_dictionary.h"
#include "eval/recognition_dataset.h"

namespace semap::eval {

// A view's descriptors, computed once; dictionaries are rebuilt from them per trial.
struct DescribedView {
  int sensor = 0;                       // TrackModeller::kLaserSensor or kRgbdSensor
  std::vector<Descriptor> descriptors;  // one per type asked for, when computable
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double odometer_m = 0.0;
};
struct DescribedRun {
  std::string subject;
  std::vector<DescribedView> views;
};

// Describes every laser view with the given types of kPpld, kTld and kSize, on both
// cores, and puts each camera view (its descriptors of the given types) in its place
// among them.
std::vector<DescribedRun> DescribeRuns(const std::vector<RecordedRun>& runs, const std::vector<DescriptorType>& types,
                                       const std::function<void(int, int)>& progress = {});

// Words of each view of each run, per type, from dictionaries built by feeding every
// descriptor of every run in a random order (thesis 4.4.5: "the dictionary is rebuilt
// every time by feeding all the descriptors from all objects in a random order").
struct WordedRuns {
  std::vector<std::vector<std::vector<Word>>> words;  // [run][view] -> words
  std::vector<std::size_t> dictionary_sizes;          // per type, in the order asked for
};
WordedRuns LearnWords(const std::vector<DescribedRun>& runs, const std::vector<DescriptorType>& types,
                      const std::vector<double>& thresholds, std::mt19937_64& rng);

// The models of one run (or of the views within [from_m, to_m] of its odometer), views
// filtered as thesis 4.3.4 says.
struct RunModels {
  BagOfViews bag;
  GraphOfViews graph;
  int views = 0;  // that passed the filter
};
RunModels BuildModels(const DescribedRun& run, const std::vector<std::vector<Word>>& words, double from_m = -1e300,
                      double to_m = 1e300);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_DESCRIBED_RUNS_H_
