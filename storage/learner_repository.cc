#include "storage/standing_columns.h"
#include "storage/learner_repository.h"

#include <functional>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "storage/graph_codec.h"

namespace semap::storage {
namespace {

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

// Where and when an observation was made: placed, x, y, learned_at, seen_from and its
// standing's columns, from column `first` on (ObservationFromRow reads them back).
Statement& BindWhere(Statement& statement, int first, const Observation& o) {
  statement.Bind(first, static_cast<int64_t>(o.placed))
      .Bind(first + 1, o.position.x())
      .Bind(first + 2, o.position.y())
      .Bind(first + 3, o.learned_at)
      .Bind(first + 4, static_cast<int64_t>(o.seen_from));
  return BindStanding(statement, first + 5, o.standing);
}

}  // namespace

absl::Status LearnerRepository::Save(absl::string_view site_id, absl::string_view clusterer, const ClusterMemory& memory,
                                     double now) {
  return db_.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<std::map<uint64_t, int64_t>> rows = SaveModels(site_id, memory);
    if (!rows.ok()) return rows.status();
    if (absl::Status s = SaveEdges(site_id, clusterer, memory, *rows); !s.ok()) return s;
    if (absl::Status s = SaveClusters(site_id, memory, *rows, now); !s.ok()) return s;
    return SaveState(site_id, clusterer, memory);
  });
}

// Models: new ones are inserted and those the memory dropped deleted (their edges and
// memberships go with them). Returns the row of every model (model id -> observation row).
absl::StatusOr<std::map<uint64_t, int64_t>> LearnerRepository::SaveModels(absl::string_view site_id,
                                                                          const ClusterMemory& memory) {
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
      "length, placed, x, y, learned_at, seen_from, support, support_m, bottom_m, top_m) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  absl::StatusOr<Statement> insert_part = db_.Prepare(
      "INSERT INTO model_parts (observation_id, part, session_id, track_id, started_at, ended_at, length, placed, x, "
      "y, learned_at, seen_from, support, support_m, bottom_m, top_m, model) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert.ok()) return insert.status();
  if (!insert_part.ok()) return insert_part.status();
  for (const auto& [id, model] : memory.models()) {
    if (stored.contains(id)) continue;
    const std::vector<uint8_t> blob = EncodeGraph(model.graph);
    absl::Status s = BindWhere(insert->Reset()
                                   .Bind(1, site_id)
                                   .Bind(2, model.session_id)
                                   .Bind(3, static_cast<int64_t>(model.track_id))
                                   .Bind(4, model.started_at)
                                   .Bind(5, model.ended_at)
                                   .Bind(6, static_cast<int64_t>(model.length))
                                   .BindBlob(7, blob)
                                   .Bind(8, static_cast<int64_t>(id))
                                   .Bind(9, model.length),
                               10, model)
                         .Run();
    if (!s.ok()) return s;
    stored[id] = db_.LastInsertRowId();
    if (absl::Status p = SaveParts(*insert_part, stored[id], model); !p.ok()) return p;
  }
  return stored;
}

absl::Status LearnerRepository::SaveParts(Statement& insert, int64_t row, const Observation& model) {
  for (std::size_t k = 0; k < model.parts.size(); ++k) {
    const Observation& part = model.parts[k];
    const std::vector<uint8_t> blob = EncodeGraph(part.graph);
    absl::Status s = BindWhere(insert.Reset()
                                   .Bind(1, row)
                                   .Bind(2, static_cast<int64_t>(k))
                                   .Bind(3, part.session_id)
                                   .Bind(4, static_cast<int64_t>(part.track_id))
                                   .Bind(5, part.started_at)
                                   .Bind(6, part.ended_at)
                                   .Bind(7, part.length),
                               8, part)
                         .BindBlob(17, blob)
                         .Run();
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status LearnerRepository::SaveEdges(absl::string_view site_id, absl::string_view clusterer,
                                          const ClusterMemory& memory, const std::map<uint64_t, int64_t>& stored) {
  // Edges: only those that appeared, went or changed weight are written (the edges of
  // dropped models went with them above). Each undirected edge is stored once, from
  // the model with the smaller id.
  std::map<std::pair<int64_t, int64_t>, double> stored_edges;
  {
    absl::StatusOr<Statement> select = db_.Prepare(
        "SELECT e.from_observation, e.to_observation, e.weight FROM similarity_edges e JOIN observations o ON "
        "o.observation_id = e.from_observation WHERE o.site_id = ? AND e.similarity = ?");
    if (!select.ok()) return select.status();
    select->Bind(1, site_id).Bind(2, clusterer);
    absl::Status read = EachRow(*select, [&] {
      stored_edges[{select->ColumnInt(0), select->ColumnInt(1)}] = select->ColumnDouble(2);
      return absl::OkStatus();
    });
    if (!read.ok()) return read;
  }
  std::map<std::pair<int64_t, int64_t>, double> edges;
  for (const auto& [id, model] : memory.models()) {
    for (const auto& [other, weight] : memory.Edges(id)) {
      if (other > id) edges[{stored.at(id), stored.at(other)}] = weight;
    }
  }
  absl::StatusOr<Statement> drop_edge =
      db_.Prepare("DELETE FROM similarity_edges WHERE from_observation = ? AND to_observation = ? AND similarity = ?");
  absl::StatusOr<Statement> put_edge = db_.Prepare(
      "INSERT OR REPLACE INTO similarity_edges (from_observation, to_observation, similarity, weight) "
      "VALUES (?, ?, ?, ?)");
  if (!drop_edge.ok()) return drop_edge.status();
  if (!put_edge.ok()) return put_edge.status();
  for (const auto& [pair, weight] : stored_edges) {
    if (edges.contains(pair)) continue;
    if (absl::Status s = drop_edge->Reset().Bind(1, pair.first).Bind(2, pair.second).Bind(3, clusterer).Run(); !s.ok()) {
      return s;
    }
  }
  for (const auto& [pair, weight] : edges) {
    if (auto it = stored_edges.find(pair); it != stored_edges.end() && it->second == weight) continue;
    absl::Status s = put_edge->Reset().Bind(1, pair.first).Bind(2, pair.second).Bind(3, clusterer).Bind(4, weight).Run();
    if (!s.ok()) return s;
  }

  return absl::OkStatus();
}

// Clusters are kept by the learner's cluster id. Those the memory no longer has are
// deleted with their memberships; returns (observation row -> cluster row) for the
// memberships that stay, and (learner id -> row) for the clusters that stay.
absl::StatusOr<LearnerRepository::StoredClusters> LearnerRepository::DropRemovedClusters(absl::string_view site_id,
                                                                                         const ClusterMemory& memory) {
  absl::StatusOr<std::map<uint64_t, int64_t>> rows = IdPairs(
      db_, "SELECT cluster_id, cluster_row FROM clusters WHERE site_id = ? AND cluster_id IS NOT NULL", site_id);
  if (!rows.ok()) return rows.status();
  absl::StatusOr<std::map<uint64_t, int64_t>> members = IdPairs(
      db_,
      "SELECT m.observation_id, m.cluster_row FROM cluster_members m JOIN observations o ON "
      "o.observation_id = m.observation_id WHERE o.site_id = ?",
      site_id);
  if (!members.ok()) return members.status();
  absl::StatusOr<Statement> drop = db_.Prepare("DELETE FROM clusters WHERE cluster_row = ?");
  if (!drop.ok()) return drop.status();
  StoredClusters stored;
  for (const auto& [cluster, row] : *rows) {
    if (memory.clusters().contains(cluster)) {
      stored.rows[cluster] = row;
    } else if (absl::Status s = drop->Reset().Bind(1, row).Run(); !s.ok()) {
      return s;
    }
  }
  std::set<int64_t> kept_rows;
  for (const auto& [cluster, row] : stored.rows) kept_rows.insert(row);
  for (const auto& [observation, row] : *members) {
    if (!kept_rows.contains(row)) continue;  // went with its cluster
    stored.members[static_cast<int64_t>(observation)] = row;
    ++stored.sizes[row];
  }
  return stored;
}

// A cluster's merged model is a function of its members, so only clusters whose
// membership changed are rewritten.
absl::Status LearnerRepository::SaveClusters(absl::string_view site_id, const ClusterMemory& memory,
                                             const std::map<uint64_t, int64_t>& model_rows, double now) {
  absl::StatusOr<StoredClusters> stored = DropRemovedClusters(site_id, memory);
  if (!stored.ok()) return stored.status();
  absl::StatusOr<Statement> insert =
      db_.Prepare("INSERT INTO clusters (site_id, created_at, merged_model, cluster_id) VALUES (?, ?, ?, ?)");
  absl::StatusOr<Statement> update = db_.Prepare("UPDATE clusters SET merged_model = ? WHERE cluster_row = ?");
  absl::StatusOr<Statement> member =
      db_.Prepare("INSERT OR REPLACE INTO cluster_members (observation_id, cluster_row) VALUES (?, ?)");
  for (const auto* st : {&insert, &update, &member}) {
    if (!st->ok()) return st->status();
  }
  for (const auto& [cluster_id, cluster] : memory.clusters()) {
    int64_t row = 0;
    bool changed = true;
    if (auto it = stored->rows.find(cluster_id); it != stored->rows.end()) {
      row = it->second;
      changed = stored->sizes[row] != cluster.members.size();
      for (ModelId m : cluster.members) {
        auto at = stored->members.find(model_rows.at(m));
        changed |= at == stored->members.end() || at->second != row;
      }
      if (!changed) continue;
      const std::vector<uint8_t> merged = EncodeGraph(cluster.merged.ToGraph());
      if (absl::Status s = update->Reset().BindBlob(1, merged).Bind(2, row).Run(); !s.ok()) return s;
    } else {
      const std::vector<uint8_t> merged = EncodeGraph(cluster.merged.ToGraph());
      absl::Status s = insert->Reset()
                           .Bind(1, site_id)
                           .Bind(2, now)
                           .BindBlob(3, merged)
                           .Bind(4, static_cast<int64_t>(cluster_id))
                           .Run();
      if (!s.ok()) return s;
      row = db_.LastInsertRowId();
    }
    // Every member of a cluster is in it, so a membership that moved is replaced here;
    // none is left pointing at a cluster it left.
    for (ModelId m : cluster.members) {
      const int64_t observation = model_rows.at(m);
      if (auto at = stored->members.find(observation); at != stored->members.end() && at->second == row) continue;
      if (absl::Status s = member->Reset().Bind(1, observation).Bind(2, row).Run(); !s.ok()) return s;
    }
  }
  return absl::OkStatus();
}

absl::Status LearnerRepository::SaveState(absl::string_view site_id, absl::string_view clusterer,
                                          const ClusterMemory& memory) {
  absl::StatusOr<Statement> state = db_.Prepare(
      "INSERT OR REPLACE INTO learner_state (site_id, clusterer, next_model_id, next_cluster_id) VALUES (?, ?, ?, ?)");
  if (!state.ok()) return state.status();
  return state->Bind(1, site_id)
      .Bind(2, clusterer)
      .Bind(3, static_cast<int64_t>(memory.next_model_id()))
      .Bind(4, static_cast<int64_t>(memory.next_cluster_id()))
      .Run();
}

namespace {

// An observation from a row whose columns, from `first`, are model, length, session_id,
// track_id, started_at, ended_at, placed, x, y, learned_at, seen_from and the standing's.
absl::StatusOr<Observation> ObservationFromRow(const Statement& row, int first) {
  absl::StatusOr<GraphOfViews> graph = DecodeGraph(row.ColumnBlob(first));
  if (!graph.ok()) return graph.status();
  Observation o;
  o.graph = std::move(*graph);
  o.length = row.ColumnDouble(first + 1);
  o.session_id = row.ColumnText(first + 2);
  o.track_id = static_cast<uint64_t>(row.ColumnInt(first + 3));
  o.started_at = row.ColumnDouble(first + 4);
  o.ended_at = row.ColumnDouble(first + 5);
  o.placed = row.ColumnInt(first + 6) != 0;
  o.position = {row.ColumnDouble(first + 7), row.ColumnDouble(first + 8)};
  o.learned_at = row.ColumnDouble(first + 9);
  o.seen_from = static_cast<uint32_t>(row.ColumnInt(first + 10));
  o.standing = StandingFromRow(row, first + 11);
  return o;
}

}  // namespace

absl::StatusOr<std::map<int64_t, std::vector<Observation>>> LearnerRepository::LoadParts(absl::string_view site_id) {
  std::map<int64_t, std::vector<Observation>> parts;
  absl::StatusOr<Statement> select = db_.Prepare(
      "SELECT p.observation_id, p.part, p.model, p.length, p.session_id, p.track_id, p.started_at, p.ended_at, "
      "p.placed, p.x, p.y, p.learned_at, p.seen_from, p.support, p.support_m, p.bottom_m, p.top_m FROM model_parts p "
      "JOIN observations o ON o.observation_id = "
      "p.observation_id WHERE o.site_id = ? ORDER BY p.observation_id, p.part");
  if (!select.ok()) return select.status();
  select->Bind(1, site_id);
  absl::Status read = EachRow(*select, [&]() -> absl::Status {
    const int64_t row = select->ColumnInt(0);
    absl::StatusOr<Observation> o = ObservationFromRow(*select, 2);
    if (!o.ok()) {
      return absl::DataLossError(
          absl::StrCat("site '", site_id, "', observation ", row, " part ", select->ColumnInt(1), ": ", o.status().message()));
    }
    std::vector<Observation>& of_row = parts[row];
    if (select->ColumnInt(1) != static_cast<int64_t>(of_row.size())) {
      return absl::DataLossError(absl::StrCat("site '", site_id, "', observation ", row, " misses part ", of_row.size()));
    }
    of_row.push_back(std::move(*o));
    return absl::OkStatus();
  });
  if (!read.ok()) return read;
  return parts;
}

absl::StatusOr<LearnerRepository::ModelOfRow> LearnerRepository::LoadModels(absl::string_view site_id,
                                                                           ClusterMemory& memory) {
  ModelOfRow model_of;
  absl::StatusOr<std::map<int64_t, std::vector<Observation>>> parts = LoadParts(site_id);
  if (!parts.ok()) return parts.status();
  absl::StatusOr<Statement> models = db_.Prepare(
      "SELECT observation_id, model_id, model, length, session_id, track_id, started_at, ended_at, placed, x, y, "
      "learned_at, seen_from, support, support_m, bottom_m, top_m FROM observations WHERE site_id = ? AND model_id IS "
      "NOT NULL ORDER BY model_id");
  if (!models.ok()) return models.status();
  models->Bind(1, site_id);
  absl::Status read = EachRow(*models, [&]() -> absl::Status {
    const auto id = static_cast<ModelId>(models->ColumnInt(1));
    absl::StatusOr<Observation> o = ObservationFromRow(*models, 2);
    if (!o.ok()) return absl::DataLossError(absl::StrCat("site '", site_id, "', model ", id, ": ", o.status().message()));
    if (auto p = parts->find(models->ColumnInt(0)); p != parts->end()) o->parts = std::move(p->second);
    if (absl::Status s = memory.RestoreModel(id, std::move(*o)); !s.ok()) return s;
    model_of[models->ColumnInt(0)] = id;
    return absl::OkStatus();
  });
  if (!read.ok()) return read;
  return model_of;
}

absl::Status LearnerRepository::LoadEdges(absl::string_view site_id, const ModelOfRow& model_of, ClusterMemory& memory) {
  absl::StatusOr<Statement> edges = db_.Prepare(
      "SELECT from_observation, to_observation, weight FROM similarity_edges WHERE from_observation IN "
      "(SELECT observation_id FROM observations WHERE site_id = ?)");
  if (!edges.ok()) return edges.status();
  edges->Bind(1, site_id);
  return EachRow(*edges, [&]() -> absl::Status {
    auto a = model_of.find(edges->ColumnInt(0)), b = model_of.find(edges->ColumnInt(1));
    if (a == model_of.end() || b == model_of.end()) {
      return absl::DataLossError(absl::StrCat("site '", site_id, "': a similarity edge joins a non-model observation"));
    }
    memory.SetEdge(a->second, b->second, edges->ColumnDouble(2));
    return absl::OkStatus();
  });
}

absl::Status LearnerRepository::LoadClusters(absl::string_view site_id, const ModelOfRow& model_of,
                                             ClusterMemory& memory) {
  absl::StatusOr<Statement> members = db_.Prepare(
      "SELECT c.cluster_id, m.observation_id FROM clusters c JOIN cluster_members m ON m.cluster_row = c.cluster_row "
      "WHERE c.site_id = ? AND c.cluster_id IS NOT NULL ORDER BY c.cluster_id");
  if (!members.ok()) return members.status();
  members->Bind(1, site_id);
  std::map<ClusterId, std::set<ModelId>> clusters;
  absl::Status read = EachRow(*members, [&]() -> absl::Status {
    auto m = model_of.find(members->ColumnInt(1));
    if (m == model_of.end()) return absl::DataLossError(absl::StrCat("site '", site_id, "': a cluster holds a non-model"));
    clusters[static_cast<ClusterId>(members->ColumnInt(0))].insert(m->second);
    return absl::OkStatus();
  });
  if (!read.ok()) return read;
  for (const auto& [id, set] : clusters) {
    if (absl::Status s = memory.RestoreCluster(id, set); !s.ok()) {
      return absl::DataLossError(absl::StrCat("site '", site_id, "': ", s.message()));
    }
  }
  return absl::OkStatus();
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
    absl::StatusOr<ModelOfRow> model_of = LoadModels(site_id, loaded.memory);
    if (!model_of.ok()) return model_of.status();
    if (absl::Status s = LoadEdges(site_id, *model_of, loaded.memory); !s.ok()) return s;
    if (absl::Status s = LoadClusters(site_id, *model_of, loaded.memory); !s.ok()) return s;
    loaded.memory.RestoreNextIds(next_model, next_cluster);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return loaded;
}

}  // namespace semap::storage
