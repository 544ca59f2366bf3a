#include "storage/site_repository.h"

#include "absl/strings/str_cat.h"

namespace semap::storage {

absl::Status SiteRepository::Create(const SiteRecord& site) {
  return db_.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> exists = db_.Prepare("SELECT 1 FROM sites WHERE site_id = ?");
    if (!exists.ok()) return exists.status();
    absl::StatusOr<bool> found = exists->Bind(1, site.site_id).Step();
    if (!found.ok()) return found.status();
    if (*found) return absl::AlreadyExistsError(absl::StrCat("site '", site.site_id, "' already exists"));
    absl::StatusOr<Statement> insert = db_.Prepare(
        "INSERT INTO sites (site_id, display_name, resolution_m, created_at) VALUES (?, ?, ?, ?)");
    if (!insert.ok()) return insert.status();
    return insert->Bind(1, site.site_id)
        .Bind(2, site.display_name)
        .Bind(3, site.resolution_m)
        .Bind(4, site.created_at)
        .Run();
  });
}

absl::StatusOr<SiteRecord> SiteRepository::Get(absl::string_view site_id) {
  SiteRecord site;
  absl::Status status = db_.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> select = db_.Prepare(
        "SELECT site_id, display_name, resolution_m, created_at FROM sites WHERE site_id = ?");
    if (!select.ok()) return select.status();
    absl::StatusOr<bool> row = select->Bind(1, site_id).Step();
    if (!row.ok()) return row.status();
    if (!*row) return absl::NotFoundError(absl::StrCat("site '", site_id, "' does not exist"));
    site = {select->ColumnText(0), select->ColumnText(1), select->ColumnDouble(2),
            select->ColumnDouble(3)};
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return site;
}

absl::StatusOr<std::vector<SiteRecord>> SiteRepository::List() {
  std::vector<SiteRecord> sites;
  absl::Status status = db_.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> select = db_.Prepare(
        "SELECT site_id, display_name, resolution_m, created_at FROM sites ORDER BY site_id");
    if (!select.ok()) return select.status();
    for (;;) {
      absl::StatusOr<bool> row = select->Step();
      if (!row.ok()) return row.status();
      if (!*row) return absl::OkStatus();
      sites.push_back({select->ColumnText(0), select->ColumnText(1), select->ColumnDouble(2),
                       select->ColumnDouble(3)});
    }
  });
  if (!status.ok()) return status;
  return sites;
}

absl::Status SiteRepository::Delete(absl::string_view site_id) {
  return db_.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> remove = db_.Prepare("DELETE FROM sites WHERE site_id = ? RETURNING 1");
    if (!remove.ok()) return remove.status();
    absl::StatusOr<bool> row = remove->Bind(1, site_id).Step();
    if (!row.ok()) return row.status();
    if (!*row) return absl::NotFoundError(absl::StrCat("site '", site_id, "' does not exist"));
    return remove->Run();
  });
}

absl::Status SiteRepository::SaveSessions(absl::string_view site_id,
                                          const std::vector<SessionRecord>& sessions) {
  return db_.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> upsert = db_.Prepare(
        "INSERT OR REPLACE INTO sessions (site_id, session_id, robot_id, started_at, last_frame_at, "
        "frames_accepted, frames_rejected, last_sequence, last_timestamp, defines_map_frame, placed, "
        "map_from_odom_x, map_from_odom_y, map_from_odom_theta, replay_from, tracking) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    if (!upsert.ok()) return upsert.status();
    for (const SessionRecord& s : sessions) {
      absl::Status written = upsert->Reset()
                                 .Bind(1, site_id)
                                 .Bind(2, s.session_id)
                                 .Bind(3, s.robot_id)
                                 .Bind(4, s.started_at)
                                 .Bind(5, s.last_frame_at)
                                 .Bind(6, static_cast<int64_t>(s.frames_accepted))
                                 .Bind(7, static_cast<int64_t>(s.frames_rejected))
                                 .Bind(8, static_cast<int64_t>(s.last_sequence))
                                 .Bind(9, s.last_timestamp)
                                 .Bind(10, static_cast<int64_t>(s.defines_map_frame))
                                 .Bind(11, static_cast<int64_t>(s.placed))
                                 .Bind(12, s.map_from_odom.x)
                                 .Bind(13, s.map_from_odom.y)
                                 .Bind(14, s.map_from_odom.theta)
                                 .Bind(15, static_cast<int64_t>(s.replay_from))
                                 .Bind(16, static_cast<int64_t>(s.tracking))
                                 .Run();
      if (!written.ok()) return written;
    }
    return absl::OkStatus();
  });
}

absl::Status SiteRepository::DeleteSessions(absl::string_view site_id, const std::vector<std::string>& session_ids) {
  if (session_ids.empty()) return absl::OkStatus();
  return db_.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> erase = db_.Prepare("DELETE FROM sessions WHERE site_id = ? AND session_id = ?");
    if (!erase.ok()) return erase.status();
    for (const std::string& id : session_ids) {
      if (absl::Status erased = erase->Reset().Bind(1, site_id).Bind(2, id).Run(); !erased.ok()) return erased;
    }
    return absl::OkStatus();
  });
}

absl::StatusOr<std::vector<SessionRecord>> SiteRepository::Sessions(absl::string_view site_id) {
  std::vector<SessionRecord> sessions;
  absl::Status status = db_.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> select = db_.Prepare(
        "SELECT session_id, robot_id, started_at, last_frame_at, frames_accepted, frames_rejected, "
        "last_sequence, last_timestamp, defines_map_frame, placed, map_from_odom_x, map_from_odom_y, "
        "map_from_odom_theta, replay_from, tracking FROM sessions WHERE site_id = ? ORDER BY started_at, session_id");
    if (!select.ok()) return select.status();
    select->Bind(1, site_id);
    for (;;) {
      absl::StatusOr<bool> row = select->Step();
      if (!row.ok()) return row.status();
      if (!*row) return absl::OkStatus();
      SessionRecord s;
      s.session_id = select->ColumnText(0);
      s.robot_id = select->ColumnText(1);
      s.started_at = select->ColumnDouble(2);
      s.last_frame_at = select->ColumnDouble(3);
      s.frames_accepted = static_cast<uint64_t>(select->ColumnInt(4));
      s.frames_rejected = static_cast<uint64_t>(select->ColumnInt(5));
      s.last_sequence = static_cast<uint64_t>(select->ColumnInt(6));
      s.last_timestamp = select->ColumnDouble(7);
      s.defines_map_frame = select->ColumnInt(8) != 0;
      s.placed = select->ColumnInt(9) != 0;
      s.map_from_odom = Pose2{select->ColumnDouble(10), select->ColumnDouble(11), select->ColumnDouble(12)};
      s.replay_from = static_cast<uint64_t>(select->ColumnInt(13));
      s.tracking = select->ColumnInt(14) != 0;
      sessions.push_back(std::move(s));
    }
  });
  if (!status.ok()) return status;
  return sessions;
}

}  // namespace semap::storage
