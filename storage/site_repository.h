#ifndef SEMAP_STORAGE_SITE_REPOSITORY_H_
#define SEMAP_STORAGE_SITE_REPOSITORY_H_

#include <string>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/pipeline/session_record.h"
#include "storage/database.h"

namespace semap::storage {

struct SiteRecord {
  std::string site_id;
  std::string display_name;
  double resolution_m = 0.05;
  double created_at = 0.0;  // Unix seconds
};

// The site aggregate: a site row and its sessions. Deleting a site deletes everything that
// hangs off it (foreign keys cascade).
class SiteRepository {
 public:
  explicit SiteRepository(Database& db) : db_(db) {}

  absl::Status Create(const SiteRecord& site);  // ALREADY_EXISTS if taken
  absl::StatusOr<SiteRecord> Get(absl::string_view site_id);  // NOT_FOUND if unknown
  absl::StatusOr<std::vector<SiteRecord>> List();
  absl::Status Delete(absl::string_view site_id);  // NOT_FOUND if unknown

  // Inserts or replaces each session's row.
  absl::Status SaveSessions(absl::string_view site_id, const std::vector<SessionRecord>& sessions);
  absl::StatusOr<std::vector<SessionRecord>> Sessions(absl::string_view site_id);
  // Deletes the sessions' rows (forgotten, core/pipeline/session_pruning.h).
  absl::Status DeleteSessions(absl::string_view site_id, const std::vector<std::string>& session_ids);

 private:
  Database& db_;
};

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_SITE_REPOSITORY_H_
