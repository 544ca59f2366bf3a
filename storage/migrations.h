#ifndef SEMAP_STORAGE_MIGRATIONS_H_
#define SEMAP_STORAGE_MIGRATIONS_H_

#include <cstdint>
#include <optional>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace semap::storage {

class Database;

// One forward step of the schema. Steps are never edited once released: a change to the
// schema is a new step, so every database file, whatever its age, reaches the same schema.
struct Migration {
  int64_t version;
  absl::string_view description;
  absl::string_view sql;
};

// Now, in the Unix seconds the schema stores times in.
double UnixNow();

const std::vector<Migration>& AllMigrations();
int64_t LatestSchemaVersion();

// The version recorded in the file; 0 for a file without a schema.
absl::StatusOr<int64_t> SchemaVersion(Database& db);

// Applies, each in its own transaction, every step above the file's version (up to
// `target`, by default the latest). A file newer than this build is FAILED_PRECONDITION:
// an old binary must not write into a schema it does not know.
absl::Status Migrate(Database& db, std::optional<int64_t> target = std::nullopt);

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_MIGRATIONS_H_
