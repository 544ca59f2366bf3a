#ifndef SEMAP_STORAGE_DATABASE_H_
#define SEMAP_STORAGE_DATABASE_H_

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "storage/statement.h"
#include "storage/write_faults.h"

struct sqlite3;

namespace semap::storage {

// One SQLite connection, shared by the whole process and made safe for it: every use goes
// through a transaction, and transactions of different threads take turns (the connection
// is one, so interleaving them would mix their statements).
//
// Opening sets WAL journaling (readers do not block the writer), foreign keys, a busy
// timeout and full synchronous commits, checks the file is a sound database, and migrates
// its schema forward.
class Database {
 public:
  struct Options {
    int busy_timeout_ms = 5000;        // wait this long for another process's lock
    bool check_integrity = true;       // PRAGMA quick_check on open
    // Opened read-only and left as it is: no journal mode set, nothing migrated (for
    // reading a file another program owns, such as a database being imported).
    bool read_only = false;
    // Refused (CANTOPEN) rather than created when the file is not there.
    bool create_if_missing = true;
    // Every commit reaches the disk before it returns (PRAGMA synchronous = FULL): what is
    // committed survives a power loss. Off (NORMAL), commits survive a crash of the
    // process but the last of them may be lost with the machine's power.
    bool sync_every_commit = true;
    // Where the writes' injected failures come from: tests give many databases (a data
    // directory's files) one set; by default each database has its own.
    std::shared_ptr<WriteFaults> faults;
  };

  // Opens or creates the file. A file that is not a SQLite database, is corrupt, has a
  // schema newer than this build, or is another application's database gets DATA_LOSS /
  // FAILED_PRECONDITION naming the file, and is not written to.
  static absl::StatusOr<std::unique_ptr<Database>> Open(const std::string& path,
                                                       const Options& options);
  static absl::StatusOr<std::unique_ptr<Database>> Open(const std::string& path) {
    return Open(path, Options{});
  }
  // A private in-memory database with the same schema, for tests.
  static absl::StatusOr<std::unique_ptr<Database>> OpenInMemory();
  // Opens without migrating, for migration tests.
  static absl::StatusOr<std::unique_ptr<Database>> OpenUnmigrated(const std::string& path);

  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // Runs `body` inside one BEGIN IMMEDIATE transaction (the write lock is taken up front,
  // so the transaction cannot fail half-way on lock upgrade): commits when it returns OK,
  // rolls back otherwise. A call made inside another transaction joins it.
  absl::Status WriteTransaction(const std::function<absl::Status()>& body);
  // Runs `body` inside one read transaction: a consistent snapshot.
  absl::Status ReadTransaction(const std::function<absl::Status()>& body);

  // For use inside a transaction body.
  absl::StatusOr<Statement> Prepare(absl::string_view sql);
  absl::Status Execute(absl::string_view sql);  // one or more statements, no results
  // The rowid of the last row this connection inserted: for use inside a transaction body.
  int64_t LastInsertRowId() const;

  const std::string& path() const { return path_; }

  // Copies the whole database into `destination` (replaced if it exists) with SQLite's
  // online backup: one consistent snapshot, taken while other connections go on writing.
  absl::Status BackupTo(const std::string& destination);

  // The database's writes fail as these say: for tests of every write path's failure.
  WriteFaults& write_faults() { return *faults_; }

 private:
  Database(sqlite3* db, std::string path, std::shared_ptr<WriteFaults> faults)
      : db_(db), path_(std::move(path)), faults_(faults ? std::move(faults) : std::make_shared<WriteFaults>()) {}
  static absl::StatusOr<std::unique_ptr<Database>> OpenConnection(const std::string& path,
                                                                  const Options& options);
  absl::Status Transaction(absl::string_view begin, const std::function<absl::Status()>& body);
  // FAILED_PRECONDITION for a database of another application; the error reading it for
  // a file that is not a database.
  absl::Status CheckOursOrEmpty();

  sqlite3* db_;
  const std::string path_;
  std::recursive_mutex mutex_;  // guards db_ and depth_: one transaction at a time
  int depth_ = 0;               // nesting of Transaction calls on the owning thread
  std::shared_ptr<WriteFaults> faults_;
};

// Removes a database file with SQLite's companions of it (its write-ahead log and shared
// memory): a log left beside a file that is not its own would be replayed onto it.
void RemoveDatabaseFile(const std::string& path);

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_DATABASE_H_
