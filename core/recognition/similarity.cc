#include "core/recognition/similarity.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace semap {

double IntersectionSizeSimilarity(const GraphOfViews& i, const GraphOfViews& j) {
  return static_cast<double>(IntersectionSize(i, j));
}

double InclusionDegree(const GraphOfViews& i, const GraphOfViews& j) {
  return i.size() == 0 ? 0.0 : static_cast<double>(IntersectionSize(i, j)) / static_cast<double>(i.size());
}

double IntersectionOverUnion(const GraphOfViews& i, const GraphOfViews& j) {
  const double common = static_cast<double>(IntersectionSize(i, j));
  const double united = static_cast<double>(i.size() + j.size()) - common;
  return united <= 0.0 ? 0.0 : common / united;
}

double OverlapCoefficient(const GraphOfViews& i, const GraphOfViews& j) {
  const std::size_t smaller = std::min(i.size(), j.size());
  return smaller == 0 ? 0.0 : static_cast<double>(IntersectionSize(i, j)) / static_cast<double>(smaller);
}

double MaxComponent(const GraphOfViews& i, const GraphOfViews& j) {
  const std::vector<std::size_t> sizes = Intersection(i, j).ComponentSizes();
  return sizes.empty() ? 0.0 : static_cast<double>(*std::max_element(sizes.begin(), sizes.end()));
}

double ModalitiesMatch(const GraphOfViews& i, const GraphOfViews& j) {
  return GraphOfViews::ModalitiesNumber(Intersection(i, j).CountByModality());
}

double JointModalitiesIntersection(const GraphOfViews& i, const GraphOfViews& j) {
  const GraphOfViews common = Intersection(i, j);
  return GraphOfViews::ModalitiesNumber(common.CountByModality()) * static_cast<double>(common.size());
}

double NormalizedJmi(const GraphOfViews& i, const GraphOfViews& j, int max_modalities) {
  if (i.size() == 0 || max_modalities <= 0) return 0.0;
  return JointModalitiesIntersection(i, j) / (max_modalities * static_cast<double>(i.size()));
}

double PerModalitiesInclusion(const GraphOfViews& i, const GraphOfViews& j) {
  const ModalityCounts own = i.CountByModality();
  const ModalityCounts common = Intersection(i, j).CountByModality();
  double sum = 0.0;
  int modalities = 0;
  for (int t = 0; t < kModalityCount; ++t) {
    if (own[t] == 0) continue;
    ++modalities;
    sum += static_cast<double>(common[t]) / own[t];
  }
  return modalities == 0 ? 0.0 : sum / modalities;
}

namespace {

class OneToOne : public GraphSimilarity {
 public:
  using Function = std::function<double(const GraphOfViews&, const GraphOfViews&)>;
  OneToOne(std::string name, Function function) : name_(std::move(name)), function_(std::move(function)) {}
  std::string_view name() const override { return name_; }
  std::vector<double> Scores(const GraphOfViews& query, const std::vector<const GraphOfViews*>& gallery) const override {
    std::vector<double> scores;
    scores.reserve(gallery.size());
    for (const GraphOfViews* model : gallery) scores.push_back(function_(query, *model));
    return scores;
  }

 private:
  std::string name_;
  Function function_;
};

// 5.9 to 5.11: the query's elements that the model holds, each weighted by the log of how
// rare it is across the gallery. Term frequency is 0 or 1 since models are sets.
class TfIdf : public GraphSimilarity {
 public:
  std::string_view name() const override { return "tf_idf"; }
  std::vector<double> Scores(const GraphOfViews& query, const std::vector<const GraphOfViews*>& gallery) const override {
    const double models = static_cast<double>(gallery.size());
    std::vector<double> scores(gallery.size(), 0.0);
    auto weigh = [&](const auto& element) {
      int holding = 0;
      for (const GraphOfViews* m : gallery) holding += m->Contains(element);
      if (holding == 0) return;
      const double idf = std::log(models / holding);
      for (std::size_t k = 0; k < gallery.size(); ++k) {
        if (gallery[k]->Contains(element)) scores[k] += idf;
      }
    };
    for (const Word& n : query.nodes()) weigh(n);
    for (const WordPair& e : query.edges()) weigh(e);
    return scores;
  }
};

// 5.12: for each modality, how the model's overlap with the query compares with the best
// overlap any gallery model has in that modality; summed, and divided by the number of
// modalities the gallery holds.
class ModalitiesConsensus : public GraphSimilarity {
 public:
  std::string_view name() const override { return "modalities_consensus"; }
  std::vector<double> Scores(const GraphOfViews& query, const std::vector<const GraphOfViews*>& gallery) const override {
    std::vector<ModalityCounts> overlaps;
    ModalityCounts best{}, present{};
    for (const GraphOfViews* m : gallery) {
      overlaps.push_back(Intersection(query, *m).CountByModality());
      const ModalityCounts own = m->CountByModality();
      for (int t = 0; t < kModalityCount; ++t) {
        best[t] = std::max(best[t], overlaps.back()[t]);
        present[t] += own[t];
      }
    }
    const int modalities = GraphOfViews::ModalitiesNumber(present);
    std::vector<double> scores(gallery.size(), 0.0);
    if (modalities == 0) return scores;
    for (std::size_t k = 0; k < gallery.size(); ++k) {
      for (int t = 0; t < kModalityCount; ++t) {
        if (best[t] > 0) scores[k] += static_cast<double>(overlaps[k][t]) / best[t];
      }
      scores[k] /= modalities;
    }
    return scores;
  }
};

}  // namespace

const std::vector<std::string>& GraphSimilarityNames() {
  static const std::vector<std::string> names = {
      "intersection_size", "inclusion_degree", "intersection_over_union", "max_component",
      "modalities_match",  "joint_modalities_intersection", "normalized_jmi", "per_modalities_inclusion",
      "tf_idf",            "modalities_consensus", "nodes_only", "edges_only", "overlap_coefficient"};
  return names;
}

std::unique_ptr<GraphSimilarity> MakeGraphSimilarity(std::string_view name, const SimilarityOptions& options) {
  const std::string n(name);
  if (n == "intersection_size") return std::make_unique<OneToOne>(n, IntersectionSizeSimilarity);
  if (n == "inclusion_degree") return std::make_unique<OneToOne>(n, InclusionDegree);
  if (n == "intersection_over_union") return std::make_unique<OneToOne>(n, IntersectionOverUnion);
  if (n == "overlap_coefficient") return std::make_unique<OneToOne>(n, OverlapCoefficient);
  if (n == "max_component") return std::make_unique<OneToOne>(n, MaxComponent);
  if (n == "modalities_match") return std::make_unique<OneToOne>(n, ModalitiesMatch);
  if (n == "joint_modalities_intersection") return std::make_unique<OneToOne>(n, JointModalitiesIntersection);
  if (n == "normalized_jmi") {
    const int max_modalities = options.max_modalities;
    return std::make_unique<OneToOne>(
        n, [max_modalities](const GraphOfViews& i, const GraphOfViews& j) { return NormalizedJmi(i, j, max_modalities); });
  }
  if (n == "per_modalities_inclusion") return std::make_unique<OneToOne>(n, PerModalitiesInclusion);
  if (n == "tf_idf") return std::make_unique<TfIdf>();
  if (n == "modalities_consensus") return std::make_unique<ModalitiesConsensus>();
  if (n == "nodes_only") {
    return std::make_unique<OneToOne>(n, [](const GraphOfViews& i, const GraphOfViews& j) {
      return static_cast<double>(Intersection(i, j).nodes().size());
    });
  }
  if (n == "edges_only") {
    return std::make_unique<OneToOne>(n, [](const GraphOfViews& i, const GraphOfViews& j) {
      return static_cast<double>(Intersection(i, j).edges().size());
    });
  }
  return nullptr;
}

int BestMatch(const std::vector<double>& scores) {
  if (scores.empty()) return -1;
  return static_cast<int>(std::max_element(scores.begin(), scores.end()) - scores.begin());
}

}  // namespace semap
