#include "storage/database.h"

#include <sqlite3.h>

#include <filesystem>

#include "absl/strings/str_cat.h"
#include "storage/migrations.h"

namespace semap::storage {

absl::StatusOr<std::unique_ptr<Database>> Database::OpenConnection(const std::string& path,
                                                                    const Options& options) {
  sqlite3* raw = nullptr;
  const int mode = options.read_only           ? SQLITE_OPEN_READONLY
                   : options.create_if_missing ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE
                                               : SQLITE_OPEN_READWRITE;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, mode | SQLITE_OPEN_FULLMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    absl::Status error = SqliteError(raw, rc, absl::StrCat("opening database ", path));
    sqlite3_close(raw);
    return error;
  }
  std::unique_ptr<Database> db(new Database(raw, path, options.faults));
  sqlite3_busy_timeout(raw, options.busy_timeout_ms);
  sqlite3_extended_result_codes(raw, 1);

  // The first statement reads the header: a file that is not a database fails here, and
  // one of another application is refused before anything is written to it.
  const bool in_memory = path == ":memory:";
  if (absl::Status ours = db->CheckOursOrEmpty(); !ours.ok()) return ours;
  const std::string file_setup = absl::StrCat("PRAGMA journal_mode = WAL; PRAGMA synchronous = ",
                                              options.sync_every_commit ? "FULL" : "NORMAL", ";");
  absl::Status setup = db->Execute(absl::StrCat("PRAGMA foreign_keys = ON;",
                                                in_memory || options.read_only ? "" : file_setup));
  if (!setup.ok()) {
    return absl::Status(setup.code(), absl::StrCat(path, " cannot be used as a semap database: ",
                                                   setup.message()));
  }
  if (options.check_integrity && !in_memory) {
    absl::StatusOr<Statement> check = db->Prepare("PRAGMA quick_check");
    if (!check.ok()) return check.status();
    absl::StatusOr<bool> row = check->Step();
    if (!row.ok()) {
      return absl::DataLossError(absl::StrCat(path, " failed its integrity check: ", row.status().message()));
    }
    if (*row && check->ColumnText(0) != "ok") {
      return absl::DataLossError(absl::StrCat(path, " is corrupt: ", check->ColumnText(0)));
    }
  }
  return db;
}

absl::Status Database::CheckOursOrEmpty() {
  absl::StatusOr<Statement> tables = Prepare(
      "SELECT count(*), coalesce(sum(name = 'schema_version'), 0) FROM sqlite_master WHERE type = 'table'");
  absl::StatusOr<bool> row = tables.ok() ? tables->Step() : absl::StatusOr<bool>(tables.status());
  if (!row.ok()) {
    return absl::Status(row.status().code(),
                        absl::StrCat(path_, " cannot be used as a semap database: ", row.status().message()));
  }
  if (tables->ColumnInt(0) > 0 && tables->ColumnInt(1) == 0) {
    return absl::FailedPreconditionError(absl::StrCat(
        path_, " is an SQLite database of another application (it has tables but no semap schema_version); "
               "semap leaves it untouched: give another --db"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<Database>> Database::Open(const std::string& path,
                                                         const Options& options) {
  absl::StatusOr<std::unique_ptr<Database>> db = OpenConnection(path, options);
  if (!db.ok() || options.read_only) return db;
  if (absl::Status migrated = Migrate(**db); !migrated.ok()) {
    return absl::Status(migrated.code(), absl::StrCat(path, ": ", migrated.message()));
  }
  return db;
}

absl::StatusOr<std::unique_ptr<Database>> Database::OpenInMemory() { return Open(":memory:"); }

absl::StatusOr<std::unique_ptr<Database>> Database::OpenUnmigrated(const std::string& path) {
  return OpenConnection(path, Options{});
}

Database::~Database() {
  // Statements are owned by callers and finalised before this; close_v2 waits for any
  // straggler rather than failing.
  sqlite3_close_v2(db_);
}

namespace {
constexpr absl::string_view kBeginWrite = "BEGIN IMMEDIATE";
}  // namespace

absl::Status Database::Transaction(absl::string_view begin,
                                   const std::function<absl::Status()>& body) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (depth_ > 0) {  // joins the enclosing transaction
    ++depth_;
    absl::Status status = body();
    --depth_;
    return status;
  }
  if (absl::Status s = Execute(begin); !s.ok()) return s;
  depth_ = 1;
  absl::Status status = body();
  depth_ = 0;
  if (status.ok() && begin == kBeginWrite) status = faults_->Check();
  if (status.ok()) {
    status = Execute("COMMIT");
    if (status.ok()) return status;
  }
  // A failed COMMIT may leave the transaction open; rolling back closes it either way.
  Execute("ROLLBACK").IgnoreError();
  return status;
}

absl::Status Database::WriteTransaction(const std::function<absl::Status()>& body) {
  return Transaction(kBeginWrite, body);
}

absl::Status Database::ReadTransaction(const std::function<absl::Status()>& body) {
  return Transaction("BEGIN DEFERRED", body);
}

absl::StatusOr<Statement> Database::Prepare(absl::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr);
  if (rc != SQLITE_OK) return SqliteError(db_, rc, absl::StrCat("preparing ", sql));
  return Statement(db_, stmt, faults_.get());
}

absl::Status Database::Execute(absl::string_view sql) {
  char* error = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error);
  if (rc == SQLITE_OK) return absl::OkStatus();
  absl::Status status = SqliteError(db_, rc, absl::StrCat("executing ", text.substr(0, 60)));
  sqlite3_free(error);
  return status;
}

absl::Status Database::BackupTo(const std::string& destination) {
  sqlite3* target = nullptr;
  int rc = sqlite3_open_v2(destination.c_str(), &target, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc != SQLITE_OK) {
    absl::Status error = SqliteError(target, rc, absl::StrCat("opening ", destination, " to back ", path_, " up into"));
    sqlite3_close(target);
    return error;
  }
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  sqlite3_backup* backup = sqlite3_backup_init(target, "main", db_, "main");
  if (backup == nullptr) {
    absl::Status error = SqliteError(target, sqlite3_errcode(target), absl::StrCat("backing ", path_, " up"));
    sqlite3_close(target);
    return error;
  }
  // All pages in one step: the copy is of one snapshot, and this connection's lock is held
  // for as long as that takes (a site's file is copied at disk speed).
  rc = sqlite3_backup_step(backup, -1);
  sqlite3_backup_finish(backup);
  absl::Status status = rc == SQLITE_DONE ? absl::OkStatus()
                                          : SqliteError(target, rc, absl::StrCat("backing ", path_, " up into ", destination));
  sqlite3_close(target);
  return status;
}

int64_t Database::LastInsertRowId() const { return sqlite3_last_insert_rowid(db_); }

void RemoveDatabaseFile(const std::string& path) {
  std::error_code ignored;
  for (const std::string& file : {path, path + "-wal", path + "-shm"}) std::filesystem::remove(file, ignored);
}

}  // namespace semap::storage
