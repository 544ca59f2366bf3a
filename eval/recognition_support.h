#ifndef SEMAP_EVAL_RECOGNITION_SUPPORT_H_
#define SEMAP_EVAL_RECOGNITION_SUPPORT_H_

#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "core/recognition/bag_of_views.h"
#include "eval/described_runs.h"

namespace semap::eval {

// What the recognition experiments share: labels, splits, answers.

std::string Percent(double rate);

// The labels (sorted object types) and each run's label index.
struct Labelled {
  std::vector<std::string> labels;
  std::vector<int> label_of;  // per run
  std::vector<std::vector<std::size_t>> runs_of;  // per label
};
Labelled LabelRuns(const std::vector<DescribedRun>& runs);

// One run of each label drawn at random: the training models of a split.
std::vector<std::size_t> OnePerLabel(const Labelled& labelled, std::mt19937_64& rng);

std::vector<RunModels> AllModels(const std::vector<DescribedRun>& runs, const WordedRuns& words);

// The answer for a scored gallery: the best model's label, -1 when nothing scored.
int Answer(const std::vector<double>& scores, const std::vector<int>& gallery_labels);

std::vector<double> BagScores(const BagOfViews& query, const std::vector<const BagOfViews*>& gallery);

// Whether `truth` is among the `k` best-scoring labels.
bool InTopK(const std::vector<double>& scores, const std::vector<int>& gallery_labels, int truth, int k);

// Descriptor types with their dictionary thresholds.
struct Setup {
  std::string name;
  std::vector<DescriptorType> types;
  std::vector<double> thresholds;
};

// For one approach trial: per label the run with the most filtered views is the truth
// model (thesis 5.4.2), the others are tests.
struct TruthSplit {
  std::vector<std::size_t> truth;  // per label
  std::vector<std::size_t> tests;
};
TruthSplit SplitByMostViews(const Labelled& labelled, const std::vector<RunModels>& models);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_RECOGNITION_SUPPORT_H_
