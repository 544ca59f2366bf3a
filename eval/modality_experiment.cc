#include "eval/modality_experiment.h"

#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/recognition/online_dictionary.h"
#include "core/recognition/rgbd_vocabulary.h"
#include "core/recognition/similarity.h"
#include "eval/recognition_support.h"

namespace semap::eval {
namespace {

const std::vector<DescriptorType> kAllTypes = {DescriptorType::kTld, DescriptorType::kSurflet, DescriptorType::kTbgr,
                                               DescriptorType::kSize, DescriptorType::kColour};

std::vector<double> Thresholds() {
  const RgbdVocabulary::Options rgbd;
  std::vector<double> t;
  for (DescriptorType type : kAllTypes) {
    t.push_back(type == DescriptorType::kSurflet ? rgbd.surflet_threshold
                : type == DescriptorType::kTbgr  ? rgbd.tbgr_threshold
                : type == DescriptorType::kColour
                    ? rgbd.colour_threshold
                    : DefaultDictionaryThreshold(type, DictionaryPrecision::kPrecise));
  }
  return t;
}

struct Rule {
  std::string name;
  std::vector<DescriptorType> kept;
};

std::vector<Rule> Rules() {
  std::vector<Rule> rules = {{"complete graph-of-views", kAllTypes}};
  for (DescriptorType t : kAllTypes) rules.push_back({absl::StrCat("only ", DescriptorTypeName(t)), {t}});
  for (DescriptorType t : kAllTypes) {
    Rule r{absl::StrCat("without ", DescriptorTypeName(t)), {}};
    for (DescriptorType u : kAllTypes) {
      if (u != t) r.kept.push_back(u);
    }
    rules.push_back(r);
  }
  rules.push_back({"laser only (tld and size)", {DescriptorType::kTld, DescriptorType::kSize}});
  return rules;
}

WordedRuns Keep(const WordedRuns& all, const std::vector<DescriptorType>& kept) {
  WordedRuns out = all;
  for (auto& run : out.words) {
    for (auto& view : run) {
      std::erase_if(view, [&](const Word& w) { return std::find(kept.begin(), kept.end(), w.type) == kept.end(); });
    }
  }
  return out;
}

struct Tally {
  int tests = 0, answered = 0, correct = 0;
  int pair_tests = 0, pair_correct = 0;  // the black and the red armchair
};

bool IsArmchairPair(const std::string& label) { return label == "armchair_black" || label == "armchair_red"; }

}  // namespace

ExperimentOutput ModalityExperiment(const std::vector<DescribedRun>& approach, const RecognitionOptions& options) {
  const Labelled labelled = LabelRuns(approach);
  const std::vector<Rule> rules = Rules();
  const std::unique_ptr<GraphSimilarity> similarity = MakeGraphSimilarity(options.modality_similarity);
  std::vector<Tally> tallies(rules.size());
  for (int t = 0; t < options.trials; ++t) {
    std::mt19937_64 rng(options.seed * 6000 + t);
    const WordedRuns all = LearnWords(approach, kAllTypes, Thresholds(), rng);
    const TruthSplit split = SplitByMostViews(labelled, AllModels(approach, all));
    for (std::size_t k = 0; k < rules.size(); ++k) {
      const std::vector<RunModels> models = AllModels(approach, Keep(all, rules[k].kept));
      std::vector<const GraphOfViews*> gallery;
      std::vector<int> gallery_labels;
      for (std::size_t label = 0; label < split.truth.size(); ++label) {
        gallery.push_back(&models[split.truth[label]].graph);
        gallery_labels.push_back(static_cast<int>(label));
      }
      for (std::size_t r : split.tests) {
        const int truth = labelled.label_of[r];
        const int answer = Answer(similarity->Scores(models[r].graph, gallery), gallery_labels);
        Tally& tally = tallies[k];
        ++tally.tests;
        tally.answered += answer >= 0;
        tally.correct += answer == truth;
        if (IsArmchairPair(labelled.labels[truth])) {
          ++tally.pair_tests;
          tally.pair_correct += answer == truth;
        }
      }
    }
  }
  ExperimentOutput out;
  out.name = "f_modalities";
  out.table.header = {"rule", "real_precision", "apparent_precision", "armchair_pair_precision", "tests"};
  auto share = [](int n, int d) { return d > 0 ? static_cast<double>(n) / d : 0.0; };
  for (std::size_t k = 0; k < rules.size(); ++k) {
    const Tally& tally = tallies[k];
    out.table.rows.push_back({rules[k].name, Percent(share(tally.correct, tally.tests)),
                              Percent(share(tally.correct, tally.answered)),
                              Percent(share(tally.pair_correct, tally.pair_tests)), absl::StrCat(tally.tests)});
  }
  out.headline["modalities_complete"] = share(tallies.front().correct, tallies.front().tests);
  out.headline["modalities_laser_only"] = share(tallies.back().correct, tallies.back().tests);
  out.headline["modalities_complete_armchairs"] = share(tallies.front().pair_correct, tallies.front().pair_tests);
  out.headline["modalities_laser_only_armchairs"] = share(tallies.back().pair_correct, tallies.back().pair_tests);
  return out;
}

}  // namespace semap::eval
