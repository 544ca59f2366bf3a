#include "core/learning/graph_clusterer.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <stdexcept>
#include <tuple>

#include "absl/strings/str_cat.h"

namespace semap {

GraphClusterer::GraphClusterer(const Options& options)
    : options_(options), similarity_(MakeGraphSimilarity(options.similarity, options.similarity_options)) {
  if (!similarity_) throw std::invalid_argument("unknown similarity '" + options.similarity + "'");
}

double GraphClusterer::Similarity(ModelId a, ModelId b) const {
  const GraphOfViews* other = &memory_.model(b).graph;
  return similarity_->Scores(memory_.model(a).graph, {other}).front();
}

double GraphClusterer::Inclusion(ModelId a, ModelId b) const {
  return InclusionDegree(memory_.model(a).graph, memory_.model(b).graph);
}

void GraphClusterer::FilterEdges(ModelId m, std::set<ModelId>& touched) {
  // The weakest go first (the newer model on ties, so that older structure stands).
  while (memory_.Edges(m).size() > options_.max_edges_per_model) {
    const auto& edges = memory_.Edges(m);
    auto weakest = edges.begin();
    for (auto it = edges.begin(); it != edges.end(); ++it) {
      if (it->second < weakest->second || (it->second == weakest->second && it->first > weakest->first)) weakest = it;
    }
    const ModelId other = weakest->first;
    memory_.RemoveEdge(m, other);
    touched.insert(other);
  }
  touched.insert(m);
}

std::string GraphClusterer::ClassOf(ModelId m) const {
  if (m == candidate_) return candidate_class_;
  return class_of_ ? class_of_(m) : std::string();
}

bool GraphClusterer::MayLink(ModelId a, ModelId b) const {
  if (held_apart_ && held_apart_(a, b)) return false;
  if (!class_of_) return true;
  const std::string ca = ClassOf(a), cb = ClassOf(b);
  return ca.empty() || cb.empty() || ca == cb;
}

void GraphClusterer::NoteLink(ModelId a, ModelId b) {
  if (!class_of_ || !candidate_class_.empty()) return;
  if (a == candidate_) candidate_class_ = ClassOf(b);
  if (b == candidate_) candidate_class_ = ClassOf(a);
}

std::vector<GraphClusterer::Compared> GraphClusterer::CompareOrder(ModelId g, const std::set<ModelId>& compared) const {
  std::vector<Compared> order;
  for (ModelId m : compared) {
    if (m != g && memory_.HasModel(m)) order.push_back({m, std::nullopt});
  }
  if (!class_of_) return order;
  // Under name constraints the strongest link decides which name the candidate takes.
  // Models never change once kept, so the similarities stay valid for the whole step.
  for (Compared& c : order) c.similarity = Similarity(g, c.model);
  std::sort(order.begin(), order.end(), [](const Compared& a, const Compared& b) {
    return *a.similarity != *b.similarity ? *a.similarity > *b.similarity : a.model < b.model;
  });
  return order;
}

void GraphClusterer::MoveLinks(const std::map<ModelId, double>& links, ModelId to, ModelId gone) {
  for (const auto& [x, weight] : links) {
    if (x == to || x == gone || !MayLink(to, x)) continue;
    memory_.SetEdge(to, x, Similarity(to, x));
    NoteLink(to, x);
  }
}

bool GraphClusterer::UpdateSimilarityGraph(ModelId g, std::set<ModelId> compared, std::set<ModelId>& touched) {
  touched.insert(g);
  for (const auto& [m, known_similarity] : CompareOrder(g, compared)) {
    if (!memory_.HasModel(m) || !MayLink(g, m)) continue;
    if (Inclusion(g, m) > options_.high_inclusion_threshold) {
      // g tells nothing m does not: discard it, and give m the links g had made.
      const std::map<ModelId, double> links = memory_.Edges(g);
      memory_.RemoveModel(g);
      touched.erase(g);
      discarded_into_ = m;
      MoveLinks(links, m, g);
      for (const auto& [x, weight] : links) touched.insert(x);
      FilterEdges(m, touched);
      return false;
    }
    if (Inclusion(m, g) > options_.high_inclusion_threshold) {
      const std::map<ModelId, double> links = memory_.Edges(m);
      for (const auto& [x, weight] : links) touched.insert(x);
      if (const ClusterId c = memory_.ClusterOf(m)) touched.insert(memory_.clusters().at(c).members.begin(),
                                                                   memory_.clusters().at(c).members.end());
      NoteLink(g, m);
      replaced_.push_back({g, m, Similarity(g, m)});
      memory_.AbsorbParts(g, memory_.model(m));
      memory_.RemoveModel(m);
      touched.erase(m);
      MoveLinks(links, g, m);
      FilterEdges(g, touched);
      continue;
    }
    const double s = known_similarity ? *known_similarity : Similarity(g, m);
    if (s > options_.low_similarity_threshold) {
      memory_.SetEdge(g, m, s);
      NoteLink(g, m);
      FilterEdges(g, touched);
      FilterEdges(m, touched);
    }
  }
  return true;
}

void GraphClusterer::ReduceClusters(const std::vector<ClusterId>& clusters) { ReduceClusters(clusters, options_.consolidate); }

void GraphClusterer::ReduceClusters(const std::vector<ClusterId>& clusters, bool unite) {
  std::vector<ClusterId> pending = clusters;
  while (!pending.empty()) {
    const ClusterId id = pending.back();
    pending.pop_back();
    auto it = memory_.clusters().find(id);
    if (it == memory_.clusters().end() || it->second.members.size() <= options_.max_models_per_cluster) continue;
    const std::set<ModelId> members = it->second.members;
    if (unite) {
      // Ours: unite the most similar pair, if similar enough, and look again.
      ModelId a = 0, b = 0;
      double strongest = -1.0;
      for (ModelId m : members) {
        for (const auto& [n, w] : memory_.Edges(m)) {
          if (n > m && members.contains(n) && w > strongest) {
            strongest = w;
            a = m;
            b = n;
          }
        }
      }
      if (a != 0 && strongest >= options_.consolidate_min_similarity) {
        std::set<ModelId> touched;
        MergeModels(a, b, touched);
        for (ClusterId c : memory_.Recluster(touched)) pending.push_back(c);
        continue;
      }
    }
    // Algorithm 6: cut the weakest edge inside the cluster, recompute, and go on with each
    // part that is still too big.
    ModelId a = 0, b = 0;
    double weakest = std::numeric_limits<double>::infinity();
    for (ModelId m : members) {
      for (const auto& [n, w] : memory_.Edges(m)) {
        if (n <= m || !members.contains(n)) continue;
        if (w < weakest) {
          weakest = w;
          a = m;
          b = n;
        }
      }
    }
    if (a == 0) continue;  // no edge: cannot happen in a component of more than one model
    memory_.RemoveEdge(a, b);
    memory_.SetCutting(true);
    for (ClusterId c : memory_.Recluster(members)) pending.push_back(c);
    memory_.SetCutting(false);
  }
}

ModelId GraphClusterer::MergeModels(ModelId a, ModelId b, std::set<ModelId>& touched) {
  Observation united;
  united.graph = Union(memory_.model(a).graph, memory_.model(b).graph);
  united.length = memory_.model(a).length + memory_.model(b).length;
  united.started_at = std::min(memory_.model(a).started_at, memory_.model(b).started_at);
  united.ended_at = std::max(memory_.model(a).ended_at, memory_.model(b).ended_at);
  united.parts = PartsOf(memory_.model(a));
  for (Observation& part : PartsOf(memory_.model(b))) united.parts.push_back(std::move(part));
  std::set<ModelId> neighbours;
  for (ModelId m : {a, b}) {
    for (const auto& [n, w] : memory_.Edges(m)) {
      if (n != a && n != b) neighbours.insert(n);
    }
  }
  const ModelId merged = memory_.AddModel(std::move(united));
  merges_.push_back({merged, a, b});
  // Join the cluster before the parts leave it, so that it keeps its id.
  if (const ClusterId c = memory_.ClusterOf(a)) memory_.AddToCluster(c, merged);
  memory_.RemoveModel(a);
  memory_.RemoveModel(b);
  for (ModelId n : neighbours) {
    if (!MayLink(merged, n)) continue;
    const double s = Similarity(merged, n);
    if (s > options_.low_similarity_threshold) memory_.SetEdge(merged, n, s);
    touched.insert(n);
  }
  FilterEdges(merged, touched);
  return merged;
}

namespace {

// The parts of one group as one model: the part itself, or their union with its parts.
Observation United(const std::vector<Observation>& parts, const std::vector<std::size_t>& group) {
  if (group.size() == 1) return parts[group.front()];
  Observation united;
  for (std::size_t i : group) {
    const Observation& part = parts[i];
    united.graph = Union(united.graph, part.graph);
    united.length += part.length;
    united.started_at = united.parts.empty() ? part.started_at : std::min(united.started_at, part.started_at);
    united.ended_at = std::max(united.ended_at, part.ended_at);
    united.parts.push_back(part);
  }
  return united;
}

}  // namespace

absl::StatusOr<std::vector<ModelId>> GraphClusterer::SplitModel(ModelId model,
                                                                const std::vector<std::vector<std::size_t>>& groups) {
  if (!memory_.HasModel(model)) return absl::InvalidArgumentError(absl::StrCat("model ", model, " is not kept"));
  const std::vector<Observation> parts = PartsOf(memory_.model(model));
  std::vector<int> uses(parts.size(), 0);
  for (const auto& group : groups) {
    if (group.empty()) return absl::InvalidArgumentError("a group of parts is empty");
    for (std::size_t i : group) {
      if (i >= parts.size()) return absl::InvalidArgumentError(absl::StrCat("model ", model, " has no part ", i));
      ++uses[i];
    }
  }
  if (std::any_of(uses.begin(), uses.end(), [](int n) { return n != 1; })) {
    return absl::InvalidArgumentError(absl::StrCat("the groups must hold each of model ", model, "'s parts once"));
  }
  const std::map<ModelId, double> links = memory_.Edges(model);
  const ClusterId cluster = memory_.ClusterOf(model);
  std::vector<ModelId> made;
  std::set<ModelId> touched;
  for (const auto& group : groups) {
    const ModelId m = memory_.AddModel(United(parts, group));
    if (cluster) memory_.AddToCluster(cluster, m);
    made.push_back(m);
    touched.insert(m);
  }
  memory_.RemoveModel(model);
  for (ModelId m : made) {
    for (const auto& [n, weight] : links) {
      if (!memory_.HasModel(n) || !MayLink(m, n)) continue;
      if (const double s = Similarity(m, n); s > options_.low_similarity_threshold) memory_.SetEdge(m, n, s);
      touched.insert(n);
    }
    FilterEdges(m, touched);
  }
  // Cut, never united: the parts' owners are not known yet, and a union could join
  // again what is being taken apart.
  ReduceClusters(memory_.Recluster(touched), /*unite=*/false);
  return made;
}

void GraphClusterer::ReduceSingletons() {
  std::vector<std::pair<double, ModelId>> singletons;
  for (const auto& [id, cluster] : memory_.clusters()) {
    if (cluster.members.size() == 1) {
      const ModelId m = *cluster.members.begin();
      singletons.emplace_back(memory_.model(m).length, m);
    }
  }
  if (singletons.size() <= options_.max_singletons) return;
  // Shortest observations first, the oldest among equals.
  std::sort(singletons.begin(), singletons.end());
  for (std::size_t k = 0; k + options_.max_singletons < singletons.size(); ++k) memory_.RemoveModel(singletons[k].second);
}

LearnResult GraphClusterer::Learn(const Observation& candidate) {
  LearnResult result;
  merges_.clear();
  discarded_into_ = 0;
  replaced_.clear();
  candidate_class_.clear();
  memory_.BeginStep();
  const std::vector<ClusterScore> ranked = Classify(candidate.graph, memory_);
  if (!ranked.empty()) {
    result.recognised = ranked.front().cluster;
    result.score = ranked.front().inclusion;
  }
  const ModelId g = memory_.AddModel(candidate);
  candidate_ = g;
  result.model = g;
  std::set<ModelId> touched{g};
  bool kept = true;
  if (ranked.empty() || ranked.front().inclusion <= options_.low_similarity_threshold) {
    // Nothing like it in memory: a singleton (Algorithm 8, line 4).
  } else if (ranked.front().inclusion >= options_.high_inclusion_threshold) {
    // Wholly explained by one cluster: compare with its models only (line 2).
    kept = UpdateSimilarityGraph(g, memory_.clusters().at(ranked.front().cluster).members, touched);
  } else {
    // The k most similar clusters and every singleton (lines 7 and 8).
    std::set<ModelId> compared;
    for (std::size_t k = 0; k < ranked.size() && k < options_.compared_clusters; ++k) {
      const auto& members = memory_.clusters().at(ranked[k].cluster).members;
      compared.insert(members.begin(), members.end());
    }
    for (const auto& [id, cluster] : memory_.clusters()) {
      if (cluster.members.size() == 1) compared.insert(*cluster.members.begin());
    }
    kept = UpdateSimilarityGraph(g, compared, touched);
  }
  ReduceClusters(memory_.Recluster(touched));
  ReduceSingletons();
  // Follow the candidate into any union it became part of.
  ModelId holder = g, explained_by = discarded_into_;
  for (const LearnResult::Merge& m : merges_) {
    if (m.first == holder || m.second == holder) holder = m.merged;
    if (m.first == explained_by || m.second == explained_by) explained_by = m.merged;
  }
  candidate_ = 0;
  result.changes = memory_.TakeChanges();
  if (!kept && memory_.HasModel(explained_by)) result.discarded_into = explained_by;
  result.merges = merges_;
  result.replaced = replaced_;
  result.kept = kept && memory_.HasModel(holder);
  if (result.kept) {
    result.kept_as = holder;
    result.cluster = memory_.ClusterOf(holder);
    result.is_new = memory_.clusters().at(result.cluster).members.size() == 1;
  }
  return result;
}

LearnResult GraphClusterer::SeparateClasses() {
  LearnResult result;
  result.kept = false;
  if (!class_of_) return result;
  memory_.BeginStep();
  std::set<ModelId> touched;
  CutForbiddenLinks(touched);
  // Names are constraints on whole clusters, not edge by edge: unnamed models can still
  // hold two names in one component.
  std::vector<std::set<ModelId>> clusters;
  for (const auto& [id, cluster] : memory_.clusters()) clusters.push_back(cluster.members);
  for (const std::set<ModelId>& members : clusters) CutBetweenClasses(members, touched);
  if (!touched.empty()) memory_.Recluster(touched);
  result.changes = memory_.TakeChanges();
  return result;
}

void GraphClusterer::CutForbiddenLinks(std::set<ModelId>& touched) {
  for (const auto& [id, model] : memory_.models()) {
    const std::map<ModelId, double> edges = memory_.Edges(id);
    for (const auto& [other, weight] : edges) {
      if (other > id && !MayLink(id, other)) {
        memory_.RemoveEdge(id, other);
        touched.insert(id);
        touched.insert(other);
      }
    }
  }
}

std::size_t GraphClusterer::CutForbiddenLinks() {
  const std::size_t before = memory_.EdgeCount();
  std::set<ModelId> touched;
  CutForbiddenLinks(touched);
  if (!touched.empty()) memory_.Recluster(touched);
  return before - memory_.EdgeCount();
}

std::size_t GraphClusterer::CutForbiddenLinksOf(const std::set<ModelId>& models) {
  std::set<ModelId> touched;
  std::size_t cut = 0;
  for (ModelId m : models) {
    if (!memory_.HasModel(m)) continue;
    const std::map<ModelId, double> edges = memory_.Edges(m);
    for (const auto& [other, weight] : edges) {
      if (MayLink(m, other)) continue;
      memory_.RemoveEdge(m, other);
      touched.insert(m);
      touched.insert(other);
      ++cut;
    }
  }
  if (!touched.empty()) memory_.Recluster(touched);
  return cut;
}

void GraphClusterer::CutBetweenClasses(const std::set<ModelId>& component, std::set<ModelId>& touched) {
  // Each unnamed model takes the name it is most strongly linked to, growing outward from
  // the named models along the strongest links first (a maximum spanning forest rooted at
  // them); the links left between two names are cut.
  std::map<ModelId, std::string> class_of;
  using Frontier = std::tuple<double, ModelId, ModelId>;  // weight, from (classed), to
  std::priority_queue<Frontier> frontier;
  for (ModelId m : component) {
    if (!memory_.HasModel(m)) continue;
    if (std::string c = ClassOf(m); !c.empty()) class_of.emplace(m, std::move(c));
  }
  std::set<std::string> names;
  for (const auto& [m, c] : class_of) names.insert(c);
  if (names.size() < 2) return;
  for (const auto& [m, c] : class_of) {
    for (const auto& [n, weight] : memory_.Edges(m)) {
      if (component.contains(n)) frontier.emplace(weight, m, n);
    }
  }
  while (!frontier.empty()) {
    const auto [weight, from, to] = frontier.top();
    frontier.pop();
    if (class_of.contains(to)) continue;
    class_of.emplace(to, class_of.at(from));
    for (const auto& [n, w] : memory_.Edges(to)) {
      if (component.contains(n) && !class_of.contains(n)) frontier.emplace(w, to, n);
    }
  }
  for (const auto& [m, c] : class_of) {
    const std::map<ModelId, double> edges = memory_.Edges(m);
    for (const auto& [n, weight] : edges) {
      auto other = class_of.find(n);
      if (n > m && other != class_of.end() && other->second != c) {
        memory_.RemoveEdge(m, n);
        touched.insert(m);
        touched.insert(n);
      }
    }
  }
}

}  // namespace semap
