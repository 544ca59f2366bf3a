#include "core/learning/cluster_memory.h"

#include <algorithm>
#include <deque>

#include "absl/strings/str_cat.h"

namespace semap {

std::vector<Observation> PartsOf(const Observation& model) {
  if (!model.parts.empty()) return model.parts;
  return {model};
}

void ClusterMemory::AbsorbParts(ModelId into, const Observation& from) {
  Observation& model = models_.at(into);
  std::vector<Observation> parts = PartsOf(model);
  for (Observation& part : PartsOf(from)) parts.push_back(std::move(part));
  model.parts = std::move(parts);
}

ModelId ClusterMemory::AddModel(Observation observation) {
  const ModelId id = next_model_++;
  models_.emplace(id, std::move(observation));
  return id;
}

void ClusterMemory::RemoveModel(ModelId id) {
  auto it = models_.find(id);
  if (it == models_.end()) return;
  if (auto e = edges_.find(id); e != edges_.end()) {
    for (const auto& [other, weight] : e->second) edges_[other].erase(id);
    edges_.erase(e);
  }
  if (journal_.open && id < journal_.first_new_model) journal_.models_at_start_removed.insert(id);
  if (const ClusterId c = ClusterOf(id)) {
    Touch(c);
    Cluster& cluster = clusters_.at(c);
    cluster.members.erase(id);
    RemoveFromMerged(c, it->second.graph);
    cluster_of_.erase(id);
    if (cluster.members.empty()) EraseCluster(c);
  }
  models_.erase(it);
}

void ClusterMemory::SetEdge(ModelId a, ModelId b, double weight) {
  if (a == b) return;
  edges_[a][b] = weight;
  edges_[b][a] = weight;
}

void ClusterMemory::RemoveEdge(ModelId a, ModelId b) {
  if (auto it = edges_.find(a); it != edges_.end()) {
    it->second.erase(b);
    if (it->second.empty()) edges_.erase(it);
  }
  if (auto it = edges_.find(b); it != edges_.end()) {
    it->second.erase(a);
    if (it->second.empty()) edges_.erase(it);
  }
}

const std::map<ModelId, double>& ClusterMemory::Edges(ModelId id) const {
  static const std::map<ModelId, double> kNone;
  auto it = edges_.find(id);
  return it == edges_.end() ? kNone : it->second;
}

std::size_t ClusterMemory::EdgeCount() const {
  std::size_t twice = 0;
  for (const auto& [id, neighbours] : edges_) twice += neighbours.size();
  return twice / 2;
}

ClusterId ClusterMemory::ClusterOf(ModelId id) const {
  auto it = cluster_of_.find(id);
  return it == cluster_of_.end() ? 0 : it->second;
}

ClusterId ClusterMemory::NewCluster(const std::set<ModelId>& members) {
  const ClusterId id = next_cluster_++;
  Touch(id, /*created=*/true);
  clusters_[id];
  SetMembers(id, members);
  return id;
}

void ClusterMemory::AddToCluster(ClusterId cluster, ModelId model) {
  Touch(cluster);
  Cluster& c = clusters_.at(cluster);
  if (!c.members.insert(model).second) return;
  AddToMerged(cluster, models_.at(model).graph);
  cluster_of_[model] = cluster;
}

void ClusterMemory::SetMembers(ClusterId cluster, const std::set<ModelId>& members) {
  Touch(cluster);
  Cluster& c = clusters_.at(cluster);
  std::vector<ModelId> leaving;
  std::set_difference(c.members.begin(), c.members.end(), members.begin(), members.end(), std::back_inserter(leaving));
  for (ModelId m : leaving) {
    RemoveFromMerged(cluster, models_.at(m).graph);
    c.members.erase(m);
    if (ClusterOf(m) == cluster) cluster_of_.erase(m);
  }
  for (ModelId m : members) {
    if (c.members.insert(m).second) AddToMerged(cluster, models_.at(m).graph);
    cluster_of_[m] = cluster;
  }
}

void ClusterMemory::RemoveCluster(ClusterId cluster) {
  auto it = clusters_.find(cluster);
  if (it == clusters_.end()) return;
  Touch(cluster);
  for (ModelId m : it->second.members) {
    if (ClusterOf(m) == cluster) cluster_of_.erase(m);
  }
  EraseCluster(cluster);
}

std::vector<std::set<ModelId>> ClusterMemory::Components(const std::set<ModelId>& seeds) const {
  std::vector<std::set<ModelId>> components;
  std::set<ModelId> seen;
  for (ModelId seed : seeds) {
    if (seen.contains(seed) || !models_.contains(seed)) continue;
    std::set<ModelId>& component = components.emplace_back();
    // Breadth-first rather than the thesis's recursion: the same components, no deep stack.
    std::deque<ModelId> queue{seed};
    seen.insert(seed);
    while (!queue.empty()) {
      const ModelId m = queue.front();
      queue.pop_front();
      component.insert(m);
      for (const auto& [next, weight] : Edges(m)) {
        if (seen.insert(next).second) queue.push_back(next);
      }
    }
  }
  return components;
}

std::vector<std::set<ModelId>> ClusterMemory::InvolvedComponents(const std::set<ModelId>& touched,
                                                                 std::set<ClusterId>& old) const {
  // Close the set over old cluster membership: a cluster a touched model was in may now
  // fall apart, and a component may reach into other clusters through a new edge.
  std::set<ModelId> involved;
  std::deque<ModelId> pending(touched.begin(), touched.end());
  std::vector<std::set<ModelId>> components;
  while (!pending.empty()) {
    const ModelId m = pending.front();
    pending.pop_front();
    if (involved.contains(m) || !models_.contains(m)) continue;
    for (const std::set<ModelId>& component : Components({m})) {
      for (ModelId x : component) {
        involved.insert(x);
        if (const ClusterId c = ClusterOf(x)) {
          for (ModelId mate : clusters_.at(c).members) {
            if (!involved.contains(mate)) pending.push_back(mate);
          }
        }
      }
      components.push_back(component);
    }
  }
  for (ModelId m : involved) {
    if (const ClusterId c = ClusterOf(m)) old.insert(c);
  }
  return components;
}

ClusterMemory::Assignment ClusterMemory::AssignIds(std::vector<std::set<ModelId>>& components) const {
  // Each component keeps the old id it overlaps most, biggest components choosing first.
  std::sort(components.begin(), components.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : *a.begin() < *b.begin();
  });
  Assignment assigned;
  std::set<ClusterId> reused;
  for (const std::set<ModelId>& component : components) {
    std::map<ClusterId, int> overlap;
    for (ModelId m : component) {
      if (const ClusterId c = ClusterOf(m); c && !reused.contains(c)) ++overlap[c];
    }
    ClusterId best = 0;
    int most = 0;
    for (const auto& [c, n] : overlap) {
      if (n > most) {
        most = n;
        best = c;
      }
    }
    if (best) reused.insert(best);
    assigned.emplace_back(best, &component);
  }
  return assigned;
}

std::vector<ClusterId> ClusterMemory::ApplyAssignment(const Assignment& assigned, const std::set<ClusterId>& old) {
  std::set<ClusterId> reused;
  for (const auto& [id, component] : assigned) {
    if (id) reused.insert(id);
  }
  for (ClusterId c : old) {
    if (!reused.contains(c)) RemoveCluster(c);
  }
  // Shrink the kept clusters first, so that a model moving between them is never counted
  // in two merged models: afterwards a model is only ever in its own component's cluster.
  for (const auto& [id, component] : assigned) {
    if (!id) continue;
    std::set<ModelId> staying;
    std::set_intersection(clusters_.at(id).members.begin(), clusters_.at(id).members.end(), component->begin(),
                          component->end(), std::inserter(staying, staying.end()));
    SetMembers(id, staying);
  }
  // Every model of a component is now in its component's kept cluster or in none.
  std::vector<ClusterId> result;
  for (const auto& [id, component] : assigned) {
    if (id) {
      SetMembers(id, *component);
      result.push_back(id);
    } else {
      result.push_back(NewCluster(*component));
    }
  }
  return result;
}

std::vector<ClusterId> ClusterMemory::Recluster(const std::set<ModelId>& touched) {
  std::set<ClusterId> old;
  std::vector<std::set<ModelId>> components = InvolvedComponents(touched, old);
  const Assignment assigned = AssignIds(components);
  return ApplyAssignment(assigned, old);
}

void ClusterMemory::AddToMerged(ClusterId cluster, const GraphOfViews& graph) {
  MergedModel& merged = clusters_.at(cluster).merged;
  for (const Word& n : graph.nodes()) {
    if (!merged.Contains(n)) node_index_[n].insert(cluster);
  }
  for (const WordPair& e : graph.edges()) {
    if (!merged.Contains(e)) edge_index_[e].insert(cluster);
  }
  merged.Add(graph);
}

namespace {

template <typename Key>
void Unindex(absl::flat_hash_map<Key, std::set<ClusterId>>& index, const Key& key, ClusterId cluster) {
  auto it = index.find(key);
  if (it == index.end()) return;
  it->second.erase(cluster);
  if (it->second.empty()) index.erase(it);
}

}  // namespace

void ClusterMemory::RemoveFromMerged(ClusterId cluster, const GraphOfViews& graph) {
  MergedModel& merged = clusters_.at(cluster).merged;
  merged.Remove(graph);
  for (const Word& n : graph.nodes()) {
    if (!merged.Contains(n)) Unindex(node_index_, n, cluster);
  }
  for (const WordPair& e : graph.edges()) {
    if (!merged.Contains(e)) Unindex(edge_index_, e, cluster);
  }
}

void ClusterMemory::EraseCluster(ClusterId cluster) {
  auto it = clusters_.find(cluster);
  if (it == clusters_.end()) return;
  for (const auto& [n, count] : it->second.merged.node_counts()) Unindex(node_index_, n, cluster);
  for (const auto& [e, count] : it->second.merged.edge_counts()) Unindex(edge_index_, e, cluster);
  clusters_.erase(it);
}

std::map<ClusterId, std::size_t> ClusterMemory::SharedCounts(const GraphOfViews& g) const {
  std::map<ClusterId, std::size_t> shared;
  for (const Word& n : g.nodes()) {
    if (auto it = node_index_.find(n); it != node_index_.end()) {
      for (ClusterId c : it->second) ++shared[c];
    }
  }
  for (const WordPair& e : g.edges()) {
    if (auto it = edge_index_.find(e); it != edge_index_.end()) {
      for (ClusterId c : it->second) ++shared[c];
    }
  }
  return shared;
}

absl::Status ClusterMemory::RestoreModel(ModelId id, Observation observation) {
  if (models_.contains(id)) return absl::DataLossError(absl::StrCat("model ", id, " restored twice"));
  models_.emplace(id, std::move(observation));
  next_model_ = std::max(next_model_, id + 1);
  return absl::OkStatus();
}

absl::Status ClusterMemory::RestoreCluster(ClusterId id, const std::set<ModelId>& members) {
  if (clusters_.contains(id)) return absl::DataLossError(absl::StrCat("cluster ", id, " restored twice"));
  for (ModelId m : members) {
    if (!models_.contains(m)) return absl::DataLossError(absl::StrCat("cluster ", id, " holds unknown model ", m));
    if (ClusterOf(m)) return absl::DataLossError(absl::StrCat("model ", m, " is in two clusters"));
  }
  clusters_[id];
  SetMembers(id, members);
  next_cluster_ = std::max(next_cluster_, id + 1);
  return absl::OkStatus();
}

void ClusterMemory::RestoreNextIds(ModelId next_model, ClusterId next_cluster) {
  next_model_ = std::max(next_model_, next_model);
  next_cluster_ = std::max(next_cluster_, next_cluster);
}

void ClusterMemory::Touch(ClusterId cluster, bool created) {
  if (!journal_.open || journal_.before.contains(cluster)) return;
  auto it = clusters_.find(cluster);
  journal_.before[cluster] = it == clusters_.end() ? std::set<ModelId>{} : it->second.members;
  if (created) {
    journal_.created.insert(cluster);
    if (journal_.cutting) journal_.created_by_cut.insert(cluster);
  }
}

void ClusterMemory::BeginStep() {
  journal_ = Journal{};
  journal_.open = true;
  journal_.first_new_model = next_model_;
}

ClusterChanges ClusterMemory::TakeChanges() {
  ClusterChanges changes;
  changes.removed_models.assign(journal_.models_at_start_removed.begin(), journal_.models_at_start_removed.end());
  // Where each model was before the step, for the models that were in a cluster.
  std::map<ModelId, ClusterId> was_in;
  for (const auto& [cluster, members] : journal_.before) {
    for (ModelId m : members) was_in[m] = cluster;
  }
  auto most_common = [](const std::map<ClusterId, int>& votes) {
    ClusterId best = 0;
    int most = 0;
    for (const auto& [c, n] : votes) {
      if (n > most) {
        best = c;
        most = n;
      }
    }
    return best;
  };
  for (const auto& [cluster, before] : journal_.before) {
    ClusterChange change{cluster, ClusterChange::Kind::kKept, 0, 0, false};
    auto now = clusters_.find(cluster);
    if (now == clusters_.end()) {
      if (journal_.created.contains(cluster)) continue;  // made and unmade within the step
      std::map<ClusterId, int> went_to;
      for (ModelId m : before) {
        if (const ClusterId c = ClusterOf(m)) ++went_to[c];
      }
      change.into = most_common(went_to);
      change.kind = change.into ? ClusterChange::Kind::kMergedInto : ClusterChange::Kind::kRemoved;
    } else if (journal_.created.contains(cluster)) {
      std::map<ClusterId, int> came_from;
      for (ModelId m : now->second.members) {
        if (auto w = was_in.find(m); w != was_in.end() && !journal_.created.contains(w->second)) ++came_from[w->second];
      }
      change.from = most_common(came_from);
      change.kind = change.from ? ClusterChange::Kind::kSplitFrom : ClusterChange::Kind::kNew;
      change.cut_for_size = journal_.created_by_cut.contains(cluster);
    }
    changes.clusters.push_back(std::move(change));
  }
  journal_ = Journal{};
  return changes;
}

namespace {

bool SameWhere(const Observation& a, const Observation& b) {
  return a.graph == b.graph && a.length == b.length && a.session_id == b.session_id && a.track_id == b.track_id &&
         a.placed == b.placed && a.position == b.position && a.learned_at == b.learned_at && a.seen_from == b.seen_from &&
         a.standing == b.standing;
}

bool SameObservation(const Observation& a, const Observation& b) {
  if (!SameWhere(a, b) || a.parts.size() != b.parts.size()) return false;
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    if (!SameWhere(a.parts[i], b.parts[i])) return false;
  }
  return true;
}

}  // namespace

bool ClusterMemory::operator==(const ClusterMemory& other) const {
  if (models_.size() != other.models_.size() || edges_ != other.edges_ || cluster_of_ != other.cluster_of_ ||
      next_model_ != other.next_model_ || next_cluster_ != other.next_cluster_) {
    return false;
  }
  for (const auto& [id, m] : models_) {
    auto it = other.models_.find(id);
    if (it == other.models_.end() || !SameObservation(it->second, m)) return false;
  }
  if (clusters_.size() != other.clusters_.size()) return false;
  for (const auto& [id, c] : clusters_) {
    auto it = other.clusters_.find(id);
    if (it == other.clusters_.end() || it->second.members != c.members || !(it->second.merged == c.merged)) return false;
  }
  return true;
}

}  // namespace semap
