#include "storage/learner_repository.h"

#include <functional>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "storage/graph_codec.h"

namespace semap::storage {
namespace {

// Steps a prepared, bound statement to its end, handing each row to `row`.
absl::Status EachRow(Statement& statement, const std::function<absl::Status()>& row) {
  for (;;) {
    absl::StatusOr<bool> more = statement.Step();
    if (!more.ok()) return more.status();
    if (!*more) return absl::OkStatus();
    if (absl::Status s = row(); !s.ok()) return s;
  }
}

// The site's (learner id -> row id) pairs of a two-column query bound to the site.
absl::StatusOr<std::map<uint64_t, int64_t>> IdPairs(Database& db, absl::string_view sql, absl::string_view site_id) {
  absl::StatusOr<Statement> select = db.Prepare(sql);
  if (!select.ok()) return select.status();
  select->Bind(1, site_id);
  std::map<uint64_t, int64_t> pairs;
  absl::Status status = EachRow(*select, [&] {
    pairs[static_cast<uint64_t>(select->ColumnInt(0))] = select->ColumnInt(1);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return pairs;
}

}  // namespace

absl::Status LearnerRepository::Save(absl::string_view site_id, absl::string_view clusterer, const ClusterMemory& memory,
                                     double now) {
  return db_.WriteTransaction([&]() -> absl::Status {
    // Models: which the store holds, by the learner's id (model id -> observation row).
    absl::StatusOr<std::map<uint64_t, int64_t>> stored_models = IdPairs(
        db_, "SELECT model_id, observation_id FROM observations WHERE site_id = ? AND model_id IS NOT NULL", site_id);
    if (!stored_models.ok()) return stored_models.status();
    std::map<uint64_t, int64_t>& stored = *stored_models;
    absl::StatusOr<Statement> drop = db_.Prepare("DELETE FROM observations WHERE observation_id = ?");
    if (!drop.ok()) return drop.status();
    for (auto it = stored.begin(); it != stored.end();) {
      if (memory.HasModel(it->first)) {
        ++it;
        continue;
      }
      if (absl::Status s = drop->Reset().Bind(1, it->second).Run(); !s.ok()) return s;
      it = stored.erase(it);
    }
    absl::StatusOr<Statement> insert = db_.Prepare(
        "INSERT INTO observations (site_id, session_id, track_id, started_at, ended_at, view_count, model, model_id, "
        "length) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    if (!insert.ok()) return insert.status();
    for (const auto& [id, model] : memory.models()) {
      if (stored.contains(id)) continue;
      const std::vector<uint8_t> blob = EncodeGraph(model.graph);
      absl::Status s = insert->Reset()
                           .Bind(1, site_id)
                           .Bind(2, model.session_id)
                           .Bind(3, static_cast<int64_t>(model.track_id))
                           .Bind(4, model.started_at)
                           .Bind(5, model.ended_at)
                           .Bind(6, static_cast<int64_t>(model.length))
                           .BindBlob(7, blob)
                           .Bind(8, static_cast<int64_t>(id))
                           .Bind(9, model.length)
                           .Run();
      if (!s.ok()) return s;
      stored[id] = db_.LastInsertRowId();
    }
    // Edges and memberships are small next to the models: rewritten whole.
    if (absl::Status s = db_.Execute(absl::StrCat(
            "DELETE FROM similarity_edges WHERE from_observation IN (SELECT observation_id FROM observations WHERE "
            "site_id = '", site_id, "'); DELETE FROM object_members WHERE observation_id IN (SELECT observation_id "
            "FROM observations WHERE site_id = '", site_id, "');"));
        !s.ok()) {
      return s;
    }
    absl::StatusOr<Statement> edge = db_.Prepare(
        "INSERT INTO similarity_edges (from_observation, to_observation, similarity, weight) VALUES (?, ?, ?, ?)");
    if (!edge.ok()) return edge.status();
    for (const auto& [id, model] : memory.models()) {
      for (const auto& [other, weight] : memory.Edges(id)) {
        if (other < id) continue;  // each undirected edge once
        absl::Status s =
            edge->Reset().Bind(1, stored.at(id)).Bind(2, stored.at(other)).Bind(3, clusterer).Bind(4, weight).Run();
        if (!s.ok()) return s;
      }
    }
    // Clusters: objects kept by the learner's cluster id.
    absl::StatusOr<std::map<uint64_t, int64_t>> stored_objects = IdPairs(
        db_, "SELECT cluster_id, object_id FROM objects WHERE site_id = ? AND cluster_id IS NOT NULL", site_id);
    if (!stored_objects.ok()) return stored_objects.status();
    const std::map<uint64_t, int64_t>& objects = *stored_objects;
    absl::StatusOr<Statement> drop_object = db_.Prepare("DELETE FROM objects WHERE object_id = ?");
    absl::StatusOr<Statement> new_object =
        db_.Prepare("INSERT INTO objects (site_id, created_at, merged_model, cluster_id) VALUES (?, ?, ?, ?)");
    absl::StatusOr<Statement> update_object = db_.Prepare("UPDATE objects SET merged_model = ? WHERE object_id = ?");
    absl::StatusOr<Statement> member = db_.Prepare("INSERT INTO object_members (observation_id, object_id) VALUES (?, ?)");
    for (const auto* st : {&drop_object, &new_object, &update_object, &member}) {
      if (!st->ok()) return st->status();
    }
    for (const auto& [cluster, object] : objects) {
      if (memory.clusters().contains(cluster)) continue;
      if (absl::Status s = drop_object->Reset().Bind(1, object).Run(); !s.ok()) return s;
    }
    for (const auto& [cluster_id, cluster] : memory.clusters()) {
      const std::vector<uint8_t> merged = EncodeGraph(cluster.merged.ToGraph());
      int64_t object = 0;
      if (auto it = objects.find(cluster_id); it != objects.end()) {
        object = it->second;
        if (absl::Status s = update_object->Reset().BindBlob(1, merged).Bind(2, object).Run(); !s.ok()) return s;
      } else {
        absl::Status s =
            new_object->Reset().Bind(1, site_id).Bind(2, now).BindBlob(3, merged).Bind(4, static_cast<int64_t>(cluster_id)).Run();
        if (!s.ok()) return s;
        object = db_.LastInsertRowId();
      }
      for (ModelId m : cluster.members) {
        if (absl::Status s = member->Reset().Bind(1, stored.at(m)).Bind(2, object).Run(); !s.ok()) return s;
      }
    }
    absl::StatusOr<Statement> state = db_.Prepare(
        "INSERT OR REPLACE INTO learner_state (site_id, clusterer, next_model_id, next_cluster_id) VALUES (?, ?, ?, ?)");
    if (!state.ok()) return state.status();
    return state->Bind(1, site_id)
        .Bind(2, clusterer)
        .Bind(3, static_cast<int64_t>(memory.next_model_id()))
        .Bind(4, static_cast<int64_t>(memory.next_cluster_id()))
        .Run();
  });
}

absl::StatusOr<LearnerRepository::Loaded> LearnerRepository::Load(absl::string_view site_id) {
  Loaded loaded;
  absl::Status status = db_.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> state =
        db_.Prepare("SELECT clusterer, next_model_id, next_cluster_id FROM learner_state WHERE site_id = ?");
    if (!state.ok()) return state.status();
    state->Bind(1, site_id);
    absl::StatusOr<bool> found = state->Step();
    if (!found.ok()) return found.status();
    if (!*found) return absl::OkStatus();
    loaded.clusterer = state->ColumnText(0);
    const auto next_model = static_cast<ModelId>(state->ColumnInt(1));
    const auto next_cluster = static_cast<ClusterId>(state->ColumnInt(2));
    std::map<int64_t, ModelId> model_of;  // observation row -> model id
    absl::StatusOr<Statement> models = db_.Prepare(
        "SELECT observation_id, model_id, model, length, session_id, track_id, started_at, ended_at FROM observations "
        "WHERE site_id = ? AND model_id IS NOT NULL ORDER BY model_id");
    if (!models.ok()) return models.status();
    models->Bind(1, site_id);
    absl::Status read_models = EachRow(*models, [&]() -> absl::Status {
      const auto id = static_cast<ModelId>(models->ColumnInt(1));
      absl::StatusOr<GraphOfViews> graph = DecodeGraph(models->ColumnBlob(2));
      if (!graph.ok()) {
        return absl::DataLossError(absl::StrCat("site '", site_id, "', model ", id, ": ", graph.status().message()));
      }
      Observation o{std::move(*graph), models->ColumnDouble(3), models->ColumnText(4),
                    static_cast<uint64_t>(models->ColumnInt(5)), models->ColumnDouble(6), models->ColumnDouble(7)};
      if (absl::Status s = loaded.memory.RestoreModel(id, std::move(o)); !s.ok()) return s;
      model_of[models->ColumnInt(0)] = id;
      return absl::OkStatus();
    });
    if (!read_models.ok()) return read_models;
    absl::StatusOr<Statement> edges = db_.Prepare(
        "SELECT from_observation, to_observation, weight FROM similarity_edges WHERE from_observation IN "
        "(SELECT observation_id FROM observations WHERE site_id = ?)");
    if (!edges.ok()) return edges.status();
    edges->Bind(1, site_id);
    absl::Status read_edges = EachRow(*edges, [&]() -> absl::Status {
      auto a = model_of.find(edges->ColumnInt(0)), b = model_of.find(edges->ColumnInt(1));
      if (a == model_of.end() || b == model_of.end()) {
        return absl::DataLossError(absl::StrCat("site '", site_id, "': a similarity edge joins a non-model observation"));
      }
      loaded.memory.SetEdge(a->second, b->second, edges->ColumnDouble(2));
      return absl::OkStatus();
    });
    if (!read_edges.ok()) return read_edges;
    absl::StatusOr<Statement> members = db_.Prepare(
        "SELECT o.cluster_id, m.observation_id FROM objects o JOIN object_members m ON m.object_id = o.object_id "
        "WHERE o.site_id = ? AND o.cluster_id IS NOT NULL ORDER BY o.cluster_id");
    if (!members.ok()) return members.status();
    members->Bind(1, site_id);
    std::map<ClusterId, std::set<ModelId>> clusters;
    absl::Status read_members = EachRow(*members, [&]() -> absl::Status {
      auto m = model_of.find(members->ColumnInt(1));
      if (m == model_of.end()) return absl::DataLossError(absl::StrCat("site '", site_id, "': an object holds a non-model"));
      clusters[static_cast<ClusterId>(members->ColumnInt(0))].insert(m->second);
      return absl::OkStatus();
    });
    if (!read_members.ok()) return read_members;
    for (const auto& [id, set] : clusters) {
      if (absl::Status s = loaded.memory.RestoreCluster(id, set); !s.ok()) {
        return absl::DataLossError(absl::StrCat("site '", site_id, "': ", s.message()));
      }
    }
    loaded.memory.RestoreNextIds(next_model, next_cluster);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return loaded;
}

}  // namespace semap::storage
