#include "storage/object_repository.h"

#include "absl/strings/str_cat.h"
#include "storage/standing_columns.h"

namespace semap::storage {
namespace {

ObjectSighting SightingFromRow(const Statement& row, int first_column) {
  ObjectSighting s;
  s.object = static_cast<ObjectId>(row.ColumnInt(first_column));
  s.session_id = row.ColumnText(first_column + 1);
  s.track_id = static_cast<uint64_t>(row.ColumnInt(first_column + 2));
  s.position = {row.ColumnDouble(first_column + 3), row.ColumnDouble(first_column + 4)};
  s.robot_time = row.ColumnDouble(first_column + 5);
  s.seen_at = row.ColumnDouble(first_column + 6);
  s.score = row.ColumnDouble(first_column + 7);
  s.moved = row.ColumnInt(first_column + 8) != 0;
  s.standing = StandingFromRow(row, first_column + 9);
  return s;
}

constexpr absl::string_view kSightingColumns =
    "object_id, session_id, track_id, x, y, robot_time, seen_at, score, moved, support, support_m, bottom_m, top_m";

}  // namespace

absl::Status ObjectRepository::Save(absl::string_view site_id, const ObjectMemory& memory) {
  if (memory.dirty().empty()) return absl::OkStatus();
  return db_.WriteTransaction([&]() -> absl::Status {
    // Rows first, so that what refers to them finds them; the forgotten go last, taking
    // their models, places and sightings with them.
    if (absl::Status s = SaveObjects(site_id, memory); !s.ok()) return s;
    if (absl::Status s = SaveSightings(site_id, memory); !s.ok()) return s;
    if (absl::Status s = SaveModels(site_id, memory); !s.ok()) return s;
    if (absl::Status s = SavePlaces(site_id, memory); !s.ok()) return s;
    if (absl::Status s = DeleteForgotten(site_id, memory); !s.ok()) return s;
    if (absl::Status s = SaveHeldApart(site_id, memory); !s.ok()) return s;
    if (absl::Status s = SavePeople(site_id, memory); !s.ok()) return s;
    absl::StatusOr<Statement> state = db_.Prepare(
        "INSERT INTO object_state (site_id, next_object_id) VALUES (?, ?) "
        "ON CONFLICT (site_id) DO UPDATE SET next_object_id = excluded.next_object_id");
    if (!state.ok()) return state.status();
    return state->Bind(1, site_id).Bind(2, static_cast<int64_t>(memory.next_id())).Run();
  });
}

absl::Status ObjectRepository::SaveObjects(absl::string_view site_id, const ObjectMemory& memory) {
  // An upsert, never REPLACE: replacing a row would cascade away its sightings.
  absl::StatusOr<Statement> upsert = db_.Prepare(
      "INSERT INTO objects (site_id, object_id, label, labelled_at, created_at, merged_into, split_from, "
      "sighting_count, has_last, last_x, last_y, last_seen, last_robot_time, last_session, seen_gone_at, "
      "moves_on_its_own, seen_from, last_support, last_support_m, last_bottom_m, last_top_m) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (site_id, object_id) DO UPDATE SET "
      "label = excluded.label, labelled_at = excluded.labelled_at, merged_into = excluded.merged_into, "
      "split_from = excluded.split_from, sighting_count = excluded.sighting_count, has_last = excluded.has_last, "
      "last_x = excluded.last_x, last_y = excluded.last_y, last_seen = excluded.last_seen, "
      "last_robot_time = excluded.last_robot_time, last_session = excluded.last_session, "
      "seen_gone_at = excluded.seen_gone_at, moves_on_its_own = excluded.moves_on_its_own, "
      "seen_from = excluded.seen_from, last_support = excluded.last_support, last_support_m = excluded.last_support_m, "
      "last_bottom_m = excluded.last_bottom_m, last_top_m = excluded.last_top_m");
  if (!upsert.ok()) return upsert.status();
  for (ObjectId id : memory.dirty().objects) {
    auto it = memory.objects().find(id);
    if (it == memory.objects().end()) continue;
    const LearnedObject& o = it->second;
    const ObjectSighting last = o.last.value_or(ObjectSighting{});
    absl::Status s = BindStanding(upsert->Reset(), 18, last.standing)
                         .Bind(1, site_id)
                         .Bind(2, static_cast<int64_t>(o.id))
                         .Bind(3, o.label)
                         .Bind(4, o.labelled_at)
                         .Bind(5, o.created_at)
                         .Bind(6, static_cast<int64_t>(o.merged_into))
                         .Bind(7, static_cast<int64_t>(o.split_from))
                         .Bind(8, static_cast<int64_t>(o.sighting_count))
                         .Bind(9, static_cast<int64_t>(o.last.has_value()))
                         .Bind(10, last.position.x())
                         .Bind(11, last.position.y())
                         .Bind(12, last.seen_at)
                         .Bind(13, last.robot_time)
                         .Bind(14, last.session_id)
                         .Bind(15, o.seen_gone_at)
                         .Bind(16, static_cast<int64_t>(o.moves_on_its_own))
                         .Bind(17, static_cast<int64_t>(o.seen_from))
                         .Run();
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status ObjectRepository::SaveSightings(absl::string_view site_id, const ObjectMemory& memory) {
  absl::StatusOr<Statement> insert = db_.Prepare(absl::StrCat("INSERT INTO sightings (site_id, ", kSightingColumns,
                                                              ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
  if (!insert.ok()) return insert.status();
  for (const ObjectSighting& s : memory.dirty().sightings) {
    if (!memory.objects().contains(s.object)) continue;  // forgotten since
    absl::Status stored = BindStanding(insert->Reset(), 11, s.standing)
                              .Bind(1, site_id)
                              .Bind(2, static_cast<int64_t>(s.object))
                              .Bind(3, s.session_id)
                              .Bind(4, static_cast<int64_t>(s.track_id))
                              .Bind(5, s.position.x())
                              .Bind(6, s.position.y())
                              .Bind(7, s.robot_time)
                              .Bind(8, s.seen_at)
                              .Bind(9, s.score)
                              .Bind(10, static_cast<int64_t>(s.moved))
                              .Run();
    if (!stored.ok()) return stored;
  }
  // A split's observations belong to the part they went to, before merges move them on.
  absl::StatusOr<Statement> move_track =
      db_.Prepare("UPDATE sightings SET object_id = ? WHERE site_id = ? AND session_id = ? AND track_id = ?");
  if (!move_track.ok()) return move_track.status();
  for (const ObjectMemory::Dirty::TrackMove& t : memory.dirty().moved_tracks) {
    absl::Status s = move_track->Reset()
                         .Bind(1, static_cast<int64_t>(t.to))
                         .Bind(2, site_id)
                         .Bind(3, t.session_id)
                         .Bind(4, static_cast<int64_t>(t.track_id))
                         .Run();
    if (!s.ok()) return s;
  }
  // A merged object's history is the keeper's, in the order the merges happened.
  absl::StatusOr<Statement> move =
      db_.Prepare("UPDATE sightings SET object_id = ? WHERE site_id = ? AND object_id = ?");
  if (!move.ok()) return move.status();
  for (const auto& [from, to] : memory.dirty().moved_history) {
    absl::Status s = move->Reset().Bind(1, static_cast<int64_t>(to)).Bind(2, site_id).Bind(3, static_cast<int64_t>(from)).Run();
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status ObjectRepository::SaveModels(absl::string_view site_id, const ObjectMemory& memory) {
  absl::StatusOr<Statement> own = db_.Prepare(
      "INSERT INTO object_models (site_id, model_id, object_id) VALUES (?, ?, ?) "
      "ON CONFLICT (site_id, model_id) DO UPDATE SET object_id = excluded.object_id");
  absl::StatusOr<Statement> drop = db_.Prepare("DELETE FROM object_models WHERE site_id = ? AND model_id = ?");
  if (!own.ok()) return own.status();
  if (!drop.ok()) return drop.status();
  for (ModelId m : memory.dirty().models) {
    const ObjectId owner = memory.OwnerOf(m);
    absl::Status s = owner ? own->Reset()
                                 .Bind(1, site_id)
                                 .Bind(2, static_cast<int64_t>(m))
                                 .Bind(3, static_cast<int64_t>(owner))
                                 .Run()
                           : drop->Reset().Bind(1, site_id).Bind(2, static_cast<int64_t>(m)).Run();
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status ObjectRepository::SavePlaces(absl::string_view site_id, const ObjectMemory& memory) {
  absl::StatusOr<Statement> clear = db_.Prepare("DELETE FROM object_places WHERE site_id = ? AND object_id = ?");
  absl::StatusOr<Statement> insert = db_.Prepare(
      "INSERT INTO object_places (site_id, object_id, place, x, y, count, last_seen) VALUES (?, ?, ?, ?, ?, ?, ?)");
  if (!clear.ok()) return clear.status();
  if (!insert.ok()) return insert.status();
  for (ObjectId id : memory.dirty().objects) {
    auto it = memory.objects().find(id);
    if (it == memory.objects().end()) continue;
    if (absl::Status s = clear->Reset().Bind(1, site_id).Bind(2, static_cast<int64_t>(id)).Run(); !s.ok()) return s;
    const std::vector<UsualPlace>& places = it->second.places;
    for (std::size_t k = 0; k < places.size(); ++k) {
      absl::Status s = insert->Reset()
                           .Bind(1, site_id)
                           .Bind(2, static_cast<int64_t>(id))
                           .Bind(3, static_cast<int64_t>(k))
                           .Bind(4, places[k].position.x())
                           .Bind(5, places[k].position.y())
                           .Bind(6, static_cast<int64_t>(places[k].count))
                           .Bind(7, places[k].last_seen)
                           .Run();
      if (!s.ok()) return s;
    }
  }
  return absl::OkStatus();
}

absl::Status ObjectRepository::SaveHeldApart(absl::string_view site_id, const ObjectMemory& memory) {
  if (!memory.dirty().apart) return absl::OkStatus();
  absl::StatusOr<Statement> clear = db_.Prepare("DELETE FROM objects_apart WHERE site_id = ?");
  absl::StatusOr<Statement> insert = db_.Prepare("INSERT INTO objects_apart (site_id, first, second) VALUES (?, ?, ?)");
  if (!clear.ok()) return clear.status();
  if (!insert.ok()) return insert.status();
  if (absl::Status s = clear->Bind(1, site_id).Run(); !s.ok()) return s;
  for (const auto& [first, second] : memory.held_apart()) {
    absl::Status s = insert->Reset()
                         .Bind(1, site_id)
                         .Bind(2, static_cast<int64_t>(first))
                         .Bind(3, static_cast<int64_t>(second))
                         .Run();
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status ObjectRepository::LoadHeldApart(absl::string_view site_id, ObjectMemory& memory) {
  absl::StatusOr<Statement> select = db_.Prepare("SELECT first, second FROM objects_apart WHERE site_id = ?");
  if (!select.ok()) return select.status();
  select->Bind(1, site_id);
  while (true) {
    absl::StatusOr<bool> row = select->Step();
    if (!row.ok()) return row.status();
    if (!*row) return absl::OkStatus();
    memory.RestoreHeldApart(static_cast<ObjectId>(select->ColumnInt(0)), static_cast<ObjectId>(select->ColumnInt(1)));
  }
}

absl::Status ObjectRepository::SavePeople(absl::string_view site_id, const ObjectMemory& memory) {
  if (!memory.dirty().people) return absl::OkStatus();
  absl::StatusOr<Statement> upsert = db_.Prepare(
      "INSERT INTO people_seen (site_id, hour, cell_x, cell_y, sightings) VALUES (?, ?, ?, ?, ?) "
      "ON CONFLICT (site_id, hour, cell_x, cell_y) DO UPDATE SET sightings = excluded.sightings");
  absl::StatusOr<Statement> drop =
      db_.Prepare("DELETE FROM people_seen WHERE site_id = ? AND hour = ? AND cell_x = ? AND cell_y = ?");
  if (!upsert.ok()) return upsert.status();
  if (!drop.ok()) return drop.status();
  for (const PeopleCount& c : memory.people().Changed()) {
    absl::Status s = upsert->Reset()
                         .Bind(1, site_id)
                         .Bind(2, c.hour)
                         .Bind(3, static_cast<int64_t>(c.cell_x))
                         .Bind(4, static_cast<int64_t>(c.cell_y))
                         .Bind(5, c.sightings)
                         .Run();
    if (!s.ok()) return s;
  }
  for (const auto& [hour, x, y] : memory.people().dropped()) {
    absl::Status s = drop->Reset()
                         .Bind(1, site_id)
                         .Bind(2, hour)
                         .Bind(3, static_cast<int64_t>(x))
                         .Bind(4, static_cast<int64_t>(y))
                         .Run();
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status ObjectRepository::LoadPeople(absl::string_view site_id, ObjectMemory& memory) {
  absl::StatusOr<Statement> select =
      db_.Prepare("SELECT hour, cell_x, cell_y, sightings FROM people_seen WHERE site_id = ?");
  if (!select.ok()) return select.status();
  select->Bind(1, site_id);
  while (true) {
    absl::StatusOr<bool> row = select->Step();
    if (!row.ok()) return row.status();
    if (!*row) return absl::OkStatus();
    memory.RestorePeople({select->ColumnInt(0), static_cast<int32_t>(select->ColumnInt(1)),
                          static_cast<int32_t>(select->ColumnInt(2)), select->ColumnInt(3)});
  }
}

absl::Status ObjectRepository::DeleteForgotten(absl::string_view site_id, const ObjectMemory& memory) {
  absl::StatusOr<Statement> drop = db_.Prepare("DELETE FROM objects WHERE site_id = ? AND object_id = ?");
  if (!drop.ok()) return drop.status();
  for (ObjectId id : memory.dirty().forgotten) {
    if (absl::Status s = drop->Reset().Bind(1, site_id).Bind(2, static_cast<int64_t>(id)).Run(); !s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status ObjectRepository::Load(absl::string_view site_id, ObjectMemory& memory) {
  return db_.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<std::map<ObjectId, LearnedObject>> objects = LoadObjects(site_id);
    if (!objects.ok()) return objects.status();
    if (absl::Status s = LoadModels(site_id, *objects); !s.ok()) return s;
    if (absl::Status s = LoadPlaces(site_id, *objects); !s.ok()) return s;
    if (absl::Status s = LoadRecent(site_id, memory.options().recent_sightings, *objects); !s.ok()) return s;
    for (auto& [id, object] : *objects) {
      if (absl::Status s = memory.Restore(std::move(object)); !s.ok()) {
        return absl::DataLossError(absl::StrCat("site '", site_id, "': ", s.message()));
      }
    }
    if (absl::Status s = LoadHeldApart(site_id, memory); !s.ok()) return s;
    if (absl::Status s = LoadPeople(site_id, memory); !s.ok()) return s;
    absl::StatusOr<Statement> state = db_.Prepare("SELECT next_object_id FROM object_state WHERE site_id = ?");
    if (!state.ok()) return state.status();
    state->Bind(1, site_id);
    absl::StatusOr<bool> found = state->Step();
    if (!found.ok()) return found.status();
    if (*found) memory.RestoreNextId(static_cast<ObjectId>(state->ColumnInt(0)));
    return absl::OkStatus();
  });
}

absl::StatusOr<std::map<ObjectId, LearnedObject>> ObjectRepository::LoadObjects(absl::string_view site_id) {
  absl::StatusOr<Statement> select = db_.Prepare(
      "SELECT object_id, label, labelled_at, created_at, merged_into, split_from, sighting_count, has_last, last_x, "
      "last_y, last_seen, last_robot_time, last_session, seen_gone_at, moves_on_its_own, seen_from, last_support, "
      "last_support_m, last_bottom_m, last_top_m FROM objects "
      "WHERE site_id = ?");
  if (!select.ok()) return select.status();
  select->Bind(1, site_id);
  std::map<ObjectId, LearnedObject> objects;
  absl::Status read = EachRow(*select, [&] {
    LearnedObject o;
    o.id = static_cast<ObjectId>(select->ColumnInt(0));
    o.label = select->ColumnText(1);
    o.labelled_at = select->ColumnDouble(2);
    o.created_at = select->ColumnDouble(3);
    o.merged_into = static_cast<ObjectId>(select->ColumnInt(4));
    o.split_from = static_cast<ObjectId>(select->ColumnInt(5));
    o.sighting_count = static_cast<uint64_t>(select->ColumnInt(6));
    if (select->ColumnInt(7) != 0) {
      ObjectSighting last;
      last.object = o.id;
      last.position = {select->ColumnDouble(8), select->ColumnDouble(9)};
      last.seen_at = select->ColumnDouble(10);
      last.robot_time = select->ColumnDouble(11);
      last.session_id = select->ColumnText(12);
      last.standing = StandingFromRow(*select, 16);
      o.last = last;
    }
    o.seen_gone_at = select->ColumnDouble(13);
    o.moves_on_its_own = select->ColumnInt(14) != 0;
    o.seen_from = static_cast<ViewSectors>(select->ColumnInt(15)) & kAllViewSectors;
    objects.emplace(o.id, std::move(o));
    return absl::OkStatus();
  });
  if (!read.ok()) return read;
  return objects;
}

absl::Status ObjectRepository::LoadModels(absl::string_view site_id, std::map<ObjectId, LearnedObject>& objects) {
  absl::StatusOr<Statement> select = db_.Prepare("SELECT model_id, object_id FROM object_models WHERE site_id = ?");
  if (!select.ok()) return select.status();
  select->Bind(1, site_id);
  return EachRow(*select, [&]() -> absl::Status {
    auto it = objects.find(static_cast<ObjectId>(select->ColumnInt(1)));
    if (it == objects.end()) {
      return absl::DataLossError(absl::StrCat("site '", site_id, "': model ", select->ColumnInt(0),
                                              " belongs to unknown object ", select->ColumnInt(1)));
    }
    it->second.models.insert(static_cast<ModelId>(select->ColumnInt(0)));
    return absl::OkStatus();
  });
}

absl::Status ObjectRepository::LoadPlaces(absl::string_view site_id, std::map<ObjectId, LearnedObject>& objects) {
  absl::StatusOr<Statement> select = db_.Prepare(
      "SELECT object_id, x, y, count, last_seen FROM object_places WHERE site_id = ? ORDER BY object_id, place");
  if (!select.ok()) return select.status();
  select->Bind(1, site_id);
  return EachRow(*select, [&]() -> absl::Status {
    auto it = objects.find(static_cast<ObjectId>(select->ColumnInt(0)));
    if (it == objects.end()) return absl::DataLossError(absl::StrCat("site '", site_id, "': a place of an unknown object"));
    it->second.places.push_back({{select->ColumnDouble(1), select->ColumnDouble(2)},
                                 static_cast<uint32_t>(select->ColumnInt(3)), select->ColumnDouble(4)});
    return absl::OkStatus();
  });
}

absl::Status ObjectRepository::LoadRecent(absl::string_view site_id, std::size_t per_object,
                                          std::map<ObjectId, LearnedObject>& objects) {
  absl::StatusOr<Statement> select = db_.Prepare(absl::StrCat(
      "SELECT ", kSightingColumns, " FROM (SELECT *, row_number() OVER (PARTITION BY object_id ORDER BY seen_at DESC, "
      "sighting_id DESC) AS k FROM sightings WHERE site_id = ?) WHERE k <= ? ORDER BY object_id, k"));
  if (!select.ok()) return select.status();
  select->Bind(1, site_id).Bind(2, static_cast<int64_t>(per_object));
  return EachRow(*select, [&]() -> absl::Status {
    ObjectSighting s = SightingFromRow(*select, 0);
    auto it = objects.find(s.object);
    if (it == objects.end()) return absl::DataLossError(absl::StrCat("site '", site_id, "': a sighting of an unknown object"));
    if (it->second.recent.empty()) it->second.last = s;  // the newest is the last
    it->second.recent.push_back(std::move(s));
    return absl::OkStatus();
  });
}

absl::StatusOr<std::vector<ObjectSighting>> ObjectRepository::Sightings(absl::string_view site_id, ObjectId object,
                                                                        std::size_t limit) {
  std::vector<ObjectSighting> sightings;
  absl::Status status = db_.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> select =
        db_.Prepare(absl::StrCat("SELECT ", kSightingColumns,
                                 " FROM sightings WHERE site_id = ? AND object_id = ? ORDER BY seen_at DESC, "
                                 "sighting_id DESC LIMIT ?"));
    if (!select.ok()) return select.status();
    select->Bind(1, site_id).Bind(2, static_cast<int64_t>(object)).Bind(3, static_cast<int64_t>(limit));
    return EachRow(*select, [&] {
      sightings.push_back(SightingFromRow(*select, 0));
      return absl::OkStatus();
    });
  });
  if (!status.ok()) return status;
  return sightings;
}

}  // namespace semap::storage
