#include "eval/recognition_support.h"

#include <algorithm>
#include <numeric>
#include <set>

#include "absl/strings/str_format.h"
#include "core/recognition/similarity.h"

namespace semap::eval {

std::string Percent(double rate) { return absl::StrFormat("%.1f", 100.0 * rate); }

Labelled LabelRuns(const std::vector<DescribedRun>& runs) {
  Labelled out;
  std::set<std::string> names;
  for (const DescribedRun& r : runs) names.insert(r.subject);
  out.labels.assign(names.begin(), names.end());
  out.runs_of.resize(out.labels.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const int label = static_cast<int>(std::lower_bound(out.labels.begin(), out.labels.end(), runs[r].subject) - out.labels.begin());
    out.label_of.push_back(label);
    out.runs_of[label].push_back(r);
  }
  return out;
}

std::vector<std::size_t> OnePerLabel(const Labelled& labelled, std::mt19937_64& rng) {
  std::vector<std::size_t> picked;
  for (const auto& candidates : labelled.runs_of) {
    picked.push_back(candidates[std::uniform_int_distribution<std::size_t>(0, candidates.size() - 1)(rng)]);
  }
  return picked;
}

std::vector<RunModels> AllModels(const std::vector<DescribedRun>& runs, const WordedRuns& words) {
  std::vector<RunModels> models;
  for (std::size_t r = 0; r < runs.size(); ++r) models.push_back(BuildModels(runs[r], words.words[r]));
  return models;
}

int Answer(const std::vector<double>& scores, const std::vector<int>& gallery_labels) {
  const int best = BestMatch(scores);
  return best < 0 || scores[best] <= 0.0 ? -1 : gallery_labels[best];
}

std::vector<double> BagScores(const BagOfViews& query, const std::vector<const BagOfViews*>& gallery) {
  std::vector<double> scores;
  for (const BagOfViews* b : gallery) scores.push_back(HistogramIntersection(query, *b));
  return scores;
}

bool InTopK(const std::vector<double>& scores, const std::vector<int>& gallery_labels, int truth, int k) {
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  for (int i = 0; i < k && i < static_cast<int>(order.size()); ++i) {
    if (scores[order[i]] > 0.0 && gallery_labels[order[i]] == truth) return true;
  }
  return false;
}


TruthSplit SplitByMostViews(const Labelled& labelled, const std::vector<RunModels>& models) {
  TruthSplit split;
  for (const auto& runs : labelled.runs_of) {
    const std::size_t best = *std::max_element(runs.begin(), runs.end(), [&](std::size_t a, std::size_t b) {
      return models[a].views < models[b].views;
    });
    split.truth.push_back(best);
    for (std::size_t r : runs) {
      if (r != best) split.tests.push_back(r);
    }
  }
  return split;
}

}  // namespace semap::eval
