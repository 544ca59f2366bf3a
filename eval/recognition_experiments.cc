#include "eval/recognition_experiments.h"

#include "eval/recognition_support.h"

#include <algorithm>
#include <array>
#include <memory>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/recognition/similarity.h"

namespace semap::eval {

ExperimentOutput ThresholdExperiment(const std::vector<DescribedRun>& spiral, const RecognitionOptions& options) {
  struct Row {
    DescriptorType type;
    double threshold;
    double thesis_size, thesis_rate;
  };
  const std::vector<Row> rows = {
      {DescriptorType::kTld, 0.1, 982, 97},  {DescriptorType::kTld, 0.2, 351, 88},  {DescriptorType::kTld, 0.3, 184, 82},
      {DescriptorType::kTld, 0.4, 111, 75},  {DescriptorType::kPpld, 0.01, 2119, 92}, {DescriptorType::kPpld, 0.02, 678, 91},
      {DescriptorType::kPpld, 0.03, 331, 89}, {DescriptorType::kPpld, 0.04, 196, 87}};
  const Labelled labelled = LabelRuns(spiral);
  ExperimentOutput out;
  out.name = "a_thresholds";
  out.table.header = {"descriptor", "threshold", "dictionary_size", "recognition_rate", "thesis_dictionary_size",
                      "thesis_recognition_rate", "tests"};
  for (const Row& row : rows) {
    Confusion confusion(absl::StrCat(DescriptorTypeName(row.type), " ", row.threshold), labelled.labels);
    double size_sum = 0.0;
    for (int t = 0; t < options.trials; ++t) {
      std::mt19937_64 rng(options.seed * 1000 + t);
      const WordedRuns words = LearnWords(spiral, {row.type}, {row.threshold}, rng);
      size_sum += static_cast<double>(words.dictionary_sizes[0]);
      const std::vector<RunModels> models = AllModels(spiral, words);
      const std::vector<std::size_t> picked = OnePerLabel(labelled, rng);
      const std::set<std::size_t> training(picked.begin(), picked.end());
      std::vector<const BagOfViews*> gallery;
      std::vector<int> gallery_labels;
      for (std::size_t label = 0; label < picked.size(); ++label) {
        gallery.push_back(&models[picked[label]].bag);
        gallery_labels.push_back(static_cast<int>(label));
      }
      for (std::size_t r = 0; r < spiral.size(); ++r) {
        if (training.contains(r)) continue;
        confusion.Add(labelled.label_of[r], Answer(BagScores(models[r].bag, gallery), gallery_labels));
      }
    }
    const double size = size_sum / options.trials;
    out.table.rows.push_back({DescriptorTypeName(row.type), absl::StrCat(row.threshold), absl::StrFormat("%.0f", size),
                              Percent(confusion.Rate()), absl::StrCat(row.thesis_size), absl::StrCat(row.thesis_rate),
                              absl::StrCat(confusion.Total())});
    const std::string key = absl::StrCat(DescriptorTypeName(row.type), "_", row.threshold);
    out.headline[key + "_rate"] = confusion.Rate();
    out.headline[key + "_dictionary"] = size;
    if ((row.type == DescriptorType::kTld && row.threshold == 0.1) || (row.type == DescriptorType::kPpld && row.threshold == 0.03)) {
      out.confusions.push_back(std::move(confusion));
    }
  }
  return out;
}

namespace {

// Per trajectory length: test windows of that length ranked first, ranked in the top 3, and
// tested, over every trial with one descriptor type.
using LengthCounts = std::map<double, std::array<int, 3>>;

LengthCounts CountByLength(const std::vector<DescribedRun>& spiral, const Labelled& labelled, DescriptorType type,
                           double threshold, const std::vector<double>& lengths, const RecognitionOptions& options) {
  constexpr int kWindowsPerRun = 5;
  LengthCounts counts;
  for (int t = 0; t < options.trials; ++t) {
    std::mt19937_64 rng(options.seed * 2000 + t);
    const WordedRuns words = LearnWords(spiral, {type}, {threshold}, rng);
    const std::vector<std::size_t> picked = OnePerLabel(labelled, rng);
    const std::set<std::size_t> trained(picked.begin(), picked.end());
    std::vector<BagOfViews> training;
    std::vector<int> gallery_labels;
    for (std::size_t label = 0; label < picked.size(); ++label) {
      training.push_back(BuildModels(spiral[picked[label]], words.words[picked[label]]).bag);
      gallery_labels.push_back(static_cast<int>(label));
    }
    std::vector<const BagOfViews*> gallery;
    for (const BagOfViews& b : training) gallery.push_back(&b);
    for (std::size_t r = 0; r < spiral.size(); ++r) {
      if (trained.contains(r) || spiral[r].views.empty()) continue;
      const double run_length = spiral[r].views.back().odometer_m;
      for (double length : lengths) {
        if (length > run_length) continue;
        for (int w = 0; w < kWindowsPerRun; ++w) {
          const double from = std::uniform_real_distribution<double>(0.0, run_length - length)(rng);
          const RunModels test = BuildModels(spiral[r], words.words[r], from, from + length);
          const std::vector<double> scores = BagScores(test.bag, gallery);
          std::array<int, 3>& c = counts[length];
          c[0] += InTopK(scores, gallery_labels, labelled.label_of[r], 1);
          c[1] += InTopK(scores, gallery_labels, labelled.label_of[r], 3);
          ++c[2];
        }
      }
    }
  }
  return counts;
}

// The type's rows, its two curves and its 4 m headline.
void AddLengthResults(DescriptorType type, const LengthCounts& counts, ExperimentOutput& out) {
  std::vector<std::pair<double, double>> top1, top3;
  for (const auto& [length, c] : counts) {
    const double r1 = static_cast<double>(c[0]) / c[2], r3 = static_cast<double>(c[1]) / c[2];
    out.table.rows.push_back({DescriptorTypeName(type), absl::StrCat(length), Percent(r1), Percent(r3), absl::StrCat(c[2])});
    top1.emplace_back(length, r1);
    top3.emplace_back(length, r3);
    if (length == 4.0) {
      out.headline[DescriptorTypeName(type) + "_4m_top1"] = r1;
      out.headline[DescriptorTypeName(type) + "_4m_top3"] = r3;
    }
  }
  out.curves[0].names.push_back(DescriptorTypeName(type) + " top-1");
  out.curves[0].lines.push_back(top1);
  out.curves[0].names.push_back(DescriptorTypeName(type) + " top-3");
  out.curves[0].lines.push_back(top3);
}

}  // namespace

ExperimentOutput TrajectoryLengthExperiment(const std::vector<DescribedRun>& spiral, const RecognitionOptions& options) {
  const Labelled labelled = LabelRuns(spiral);
  const std::vector<std::pair<DescriptorType, double>> descriptors = {{DescriptorType::kPpld, 0.03},
                                                                      {DescriptorType::kTld, 0.1}};
  const std::vector<double> lengths = {1, 2, 3, 4, 5, 6, 8, 10, 12};
  ExperimentOutput out;
  out.name = "b_trajectory_length";
  out.table.header = {"descriptor", "length_m", "top1_rate", "top3_rate", "tests"};
  out.curves.push_back({"recognition against trajectory length (spirals)", "trajectory length (m)", "rate (%)", {}, {}});
  for (const auto& [type, threshold] : descriptors) {
    AddLengthResults(type, CountByLength(spiral, labelled, type, threshold, lengths, options), out);
  }
  return out;
}

namespace {

const Setup kTldOnly{"tld only", {DescriptorType::kTld}, {0.1}};
const Setup kCoarse{"coarse", {DescriptorType::kTld, DescriptorType::kSize}, {0.1, 0.01}};
const Setup kPrecise{"precise", {DescriptorType::kTld, DescriptorType::kSize}, {0.05, 0.0025}};

}  // namespace

ExperimentOutput ModelExperiment(const std::vector<DescribedRun>& approach, const RecognitionOptions& options) {
  const Labelled labelled = LabelRuns(approach);
  // Tables 5.3 and 5.4 (the thesis's coarse and precise rows use five descriptor types).
  const std::map<std::pair<std::string, std::string>, double> thesis = {
      {{"tld only", "bag_of_views"}, 71},  {{"tld only", "graph_of_views"}, 75}, {{"coarse", "bag_of_views"}, 59},
      {{"coarse", "graph_of_views"}, 72},  {{"coarse", "nodes_only"}, 62},       {{"coarse", "edges_only"}, 72.5},
      {{"precise", "bag_of_views"}, 72},   {{"precise", "graph_of_views"}, 81},  {{"precise", "nodes_only"}, 80},
      {{"precise", "edges_only"}, 76}};
  const std::vector<std::string> methods = {"bag_of_views", "graph_of_views", "nodes_only", "edges_only"};
  ExperimentOutput out;
  out.name = "c_bag_against_graph";
  out.table.header = {"setup", "model", "recognition_rate", "thesis_rate", "tests"};
  for (const Setup& setup : {kTldOnly, kCoarse, kPrecise}) {
    std::vector<Confusion> confusions;
    for (const std::string& m : methods) confusions.emplace_back(absl::StrCat(setup.name, " ", m), labelled.labels);
    for (int t = 0; t < options.trials; ++t) {
      std::mt19937_64 rng(options.seed * 3000 + t);
      const std::vector<RunModels> models = AllModels(approach, LearnWords(approach, setup.types, setup.thresholds, rng));
      const TruthSplit split = SplitByMostViews(labelled, models);
      std::vector<const BagOfViews*> bags;
      std::vector<const GraphOfViews*> graphs;
      std::vector<int> gallery_labels;
      for (std::size_t label = 0; label < split.truth.size(); ++label) {
        bags.push_back(&models[split.truth[label]].bag);
        graphs.push_back(&models[split.truth[label]].graph);
        gallery_labels.push_back(static_cast<int>(label));
      }
      for (std::size_t r : split.tests) {
        const int truth = labelled.label_of[r];
        confusions[0].Add(truth, Answer(BagScores(models[r].bag, bags), gallery_labels));
        for (std::size_t m = 1; m < methods.size(); ++m) {
          const std::string similarity = m == 1 ? "intersection_size" : methods[m];
          confusions[m].Add(truth, Answer(MakeGraphSimilarity(similarity)->Scores(models[r].graph, graphs), gallery_labels));
        }
      }
    }
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const auto it = thesis.find({setup.name, methods[m]});
      out.table.rows.push_back({setup.name, methods[m], Percent(confusions[m].Rate()),
                                it == thesis.end() ? "" : absl::StrCat(it->second), absl::StrCat(confusions[m].Total())});
      std::string key = absl::StrCat(setup.name, "_", methods[m]);
      std::replace(key.begin(), key.end(), ' ', '_');
      out.headline[key] = confusions[m].Rate();
    }
    if (setup.name == "precise") {
      out.confusions.push_back(confusions[0]);
      out.confusions.push_back(confusions[1]);
    }
  }
  return out;
}

ExperimentOutput SimilarityExperiment(const std::vector<DescribedRun>& approach, const RecognitionOptions& options) {
  const Labelled labelled = LabelRuns(approach);
  const std::map<std::string, double> thesis = {
      {"modalities_consensus", 83.5}, {"tf_idf", 83.3},          {"joint_modalities_intersection", 83.2},
      {"normalized_jmi", 83.2},       {"intersection_size", 82.2}, {"inclusion_degree", 82.2},
      {"per_modalities_inclusion", 80.8}, {"intersection_over_union", 78.3}, {"max_component", 67.8},
      {"modalities_match", 53.6}};
  const std::vector<std::string>& names = GraphSimilarityNames();
  std::vector<Confusion> confusions;
  for (const std::string& n : names) confusions.emplace_back(n, labelled.labels);
  for (int t = 0; t < options.trials; ++t) {
    std::mt19937_64 rng(options.seed * 4000 + t);
    const std::vector<RunModels> models = AllModels(approach, LearnWords(approach, kPrecise.types, kPrecise.thresholds, rng));
    const TruthSplit split = SplitByMostViews(labelled, models);
    std::vector<const GraphOfViews*> graphs;
    std::vector<int> gallery_labels;
    for (std::size_t label = 0; label < split.truth.size(); ++label) {
      graphs.push_back(&models[split.truth[label]].graph);
      gallery_labels.push_back(static_cast<int>(label));
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::unique_ptr<GraphSimilarity> similarity = MakeGraphSimilarity(names[k]);
      for (std::size_t r : split.tests) {
        confusions[k].Add(labelled.label_of[r], Answer(similarity->Scores(models[r].graph, graphs), gallery_labels));
      }
    }
  }
  ExperimentOutput out;
  out.name = "d_similarities";
  out.table.header = {"similarity", "recognition_rate", "thesis_rate", "tests"};
  std::string best;
  double best_rate = -1.0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto it = thesis.find(names[k]);
    out.table.rows.push_back({names[k], Percent(confusions[k].Rate()), it == thesis.end() ? "" : absl::StrCat(it->second),
                              absl::StrCat(confusions[k].Total())});
    out.headline["similarity_" + names[k]] = confusions[k].Rate();
    if (confusions[k].Rate() > best_rate) {
      best_rate = confusions[k].Rate();
      best = names[k];
    }
  }
  out.headline["best_similarity_rate"] = best_rate;
  return out;
}

namespace {

// Table 5.7's galleries for k labelled runs per object, drawn at random: each object's k
// models united into one, and the same k models apart; the object's other runs are tests.
struct LabelledGalleries {
  std::vector<GraphOfViews> merged;
  std::vector<const GraphOfViews*> separate;
  std::vector<int> merged_labels, separate_labels;
  std::vector<std::size_t> test_runs;
};

LabelledGalleries DrawGalleries(const Labelled& labelled, const std::vector<RunModels>& models, int k,
                                std::mt19937_64& rng) {
  LabelledGalleries g;
  for (std::size_t label = 0; label < labelled.runs_of.size(); ++label) {
    std::vector<std::size_t> runs = labelled.runs_of[label];
    std::shuffle(runs.begin(), runs.end(), rng);
    GraphOfViews united;
    for (int i = 0; i < k; ++i) {
      united = Union(united, models[runs[i]].graph);
      g.separate.push_back(&models[runs[i]].graph);
      g.separate_labels.push_back(static_cast<int>(label));
    }
    g.merged.push_back(std::move(united));
    g.merged_labels.push_back(static_cast<int>(label));
    g.test_runs.insert(g.test_runs.end(), runs.begin() + k, runs.end());
  }
  return g;
}

// Per similarity and k: merged answers right, separate answers right, tests.
using MergingCounts = std::vector<std::vector<std::array<int, 3>>>;

void AddMergingRows(const std::vector<std::string>& names, const MergingCounts& counts, int max_labelled,
                    ExperimentOutput& out) {
  // Table 5.7: k = 1 (one column), then merged and not for k = 2 to 5.
  const std::map<std::string, std::vector<double>> thesis = {
      {"normalized_jmi", {79.0, 89.2, 88.1, 91.6, 89.3, 95.6, 93.0, 96.8, 93.2}},
      {"inclusion_degree", {78.4, 89.4, 89.4, 91.4, 88.9, 94.6, 93.3, 96.8, 93.7}},
      {"tf_idf", {78.0, 89.2, 89.2, 91.8, 89.1, 95.6, 94.3, 96.3, 94.2}},
      {"modalities_consensus", {78.4, 87.6, 86.7, 89.7, 89.3, 94.6, 92.4, 96.3, 93.2}}};
  for (std::size_t n = 0; n < names.size(); ++n) {
    for (int k = 1; k <= max_labelled; ++k) {
      const auto& c = counts[n][k];
      const double merged_rate = c[2] == 0 ? 0.0 : static_cast<double>(c[0]) / c[2];
      const double separate_rate = c[2] == 0 ? 0.0 : static_cast<double>(c[1]) / c[2];
      const std::vector<double>& th = thesis.at(names[n]);
      const std::string thesis_merged = k == 1 ? absl::StrCat(th[0]) : absl::StrCat(th[2 * k - 3]);
      const std::string thesis_separate = k == 1 ? absl::StrCat(th[0]) : absl::StrCat(th[2 * k - 2]);
      out.table.rows.push_back({names[n], absl::StrCat(k), Percent(merged_rate), Percent(separate_rate), thesis_merged,
                                thesis_separate, absl::StrCat(c[2])});
      out.headline[absl::StrCat("merged_", k, "_", names[n])] = merged_rate;
      out.headline[absl::StrCat("separate_", k, "_", names[n])] = separate_rate;
    }
  }
}

}  // namespace

ExperimentOutput MergingExperiment(const std::vector<DescribedRun>& approach, const RecognitionOptions& options) {
  const Labelled labelled = LabelRuns(approach);
  const std::vector<std::string> names = {"normalized_jmi", "inclusion_degree", "tf_idf", "modalities_consensus"};
  std::size_t fewest_runs = SIZE_MAX;
  for (const auto& runs : labelled.runs_of) fewest_runs = std::min(fewest_runs, runs.size());
  const int max_labelled = static_cast<int>(std::min<std::size_t>(5, fewest_runs > 0 ? fewest_runs - 1 : 0));
  ExperimentOutput out;
  out.name = "e_merging";
  out.table.header = {"similarity", "models_per_label", "merged_rate", "separate_rate", "thesis_merged", "thesis_separate", "tests"};
  MergingCounts counts(names.size(), std::vector<std::array<int, 3>>(max_labelled + 1));
  std::vector<std::unique_ptr<GraphSimilarity>> similarities;
  for (const std::string& name : names) similarities.push_back(MakeGraphSimilarity(name));
  for (int t = 0; t < options.trials; ++t) {
    std::mt19937_64 rng(options.seed * 5000 + t);
    const std::vector<RunModels> models = AllModels(approach, LearnWords(approach, kPrecise.types, kPrecise.thresholds, rng));
    for (int k = 1; k <= max_labelled; ++k) {
      const LabelledGalleries g = DrawGalleries(labelled, models, k, rng);
      std::vector<const GraphOfViews*> merged_gallery;
      for (const GraphOfViews& m : g.merged) merged_gallery.push_back(&m);
      for (std::size_t n = 0; n < names.size(); ++n) {
        for (std::size_t r : g.test_runs) {
          const int truth = labelled.label_of[r];
          counts[n][k][0] += Answer(similarities[n]->Scores(models[r].graph, merged_gallery), g.merged_labels) == truth;
          counts[n][k][1] += Answer(similarities[n]->Scores(models[r].graph, g.separate), g.separate_labels) == truth;
          ++counts[n][k][2];
        }
      }
    }
  }
  AddMergingRows(names, counts, max_labelled, out);
  return out;
}

}  // namespace semap::eval
