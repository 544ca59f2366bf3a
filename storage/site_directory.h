#ifndef SEMAP_STORAGE_SITE_DIRECTORY_H_
#define SEMAP_STORAGE_SITE_DIRECTORY_H_

#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "storage/database.h"
#include "storage/site_file.h"
#include "storage/site_repository.h"

namespace semap::storage {

// A data directory: one SQLite file per site, and a small catalogue listing them.
//
//   DIR/catalogue.semap          the sites' records, and the single-file databases imported
//   DIR/sites/SITE_ID.semap      one site: its record, map, sessions, dictionaries, learner
//                                and objects, and nothing of any other site
//
// So a site can be copied, backed up (Backup, while it is written) or moved to another
// server's directory as one file, as RTAB-Map keeps one map in one file; sites store in
// parallel, each through its own connection; and a damaged file fails only its own site.
// Site files and the catalogue share one schema (storage/migrations.h), each using its part.
class SiteDirectory {
 public:
  struct Options {
    // For every file of the directory; its `faults`, when not given, are made once and
    // shared by all of them, so that a test can fail the directory's writes wherever
    // they go.
    Database::Options database;
    // Only read, beside a server that may be running on it (semap-admin): nothing is
    // recovered, adopted, created or migrated, every file is opened read only, and the
    // directory's lock is not taken. Create, Delete and Adopt are FAILED_PRECONDITION.
    bool read_only = false;
  };

  // Creates the directory if missing, takes its lock (one server a directory: a second
  // gets FAILED_PRECONDITION) and opens (or creates) its catalogue. Deletes a crash
  // interrupted are finished, and site files the catalogue does not list are adopted: one
  // created just before a crash, or one copied in from elsewhere while the server was down
  // (a file whose name and contents disagree, or that cannot be read, is reported and left).
  static absl::StatusOr<std::unique_ptr<SiteDirectory>> Open(const std::string& path, Options options);
  static absl::StatusOr<std::unique_ptr<SiteDirectory>> Open(const std::string& path) {
    return Open(path, Options{});
  }
  ~SiteDirectory();
  SiteDirectory(const SiteDirectory&) = delete;
  SiteDirectory& operator=(const SiteDirectory&) = delete;

  // Creates the site's file holding its record, then lists it; ALREADY_EXISTS if taken.
  absl::Status Create(const SiteRecord& record);
  // Removes the site's file and its catalogue row; NOT_FOUND if unknown. The caller must
  // hold no open SiteFile of it.
  absl::Status Delete(absl::string_view site_id);
  absl::StatusOr<std::vector<SiteRecord>> List();
  // The site's file, opened and migrated to this build's schema: NOT_FOUND for a site the
  // catalogue does not list, DATA_LOSS naming the file for one missing or damaged. Its
  // integrity is checked (PRAGMA quick_check, which reads the whole file) the first time
  // this directory opens it, not again each time a released site is loaded.
  absl::StatusOr<std::unique_ptr<SiteFile>> OpenSite(absl::string_view site_id);
  // Copies the site's file into `destination` with SQLite's online backup: one consistent
  // snapshot, while the server goes on writing it. The copy is itself a site file.
  absl::Status Backup(absl::string_view site_id, const std::string& destination);

  // Lists a site whose file is already in place (a site file moved in, or one an import
  // wrote): reads the record from the file itself. ALREADY_EXISTS if listed.
  absl::Status Adopt(absl::string_view site_id);

  const std::string& path() const { return path_; }
  std::string SiteFilePath(absl::string_view site_id) const;
  // Where an import writes a site's file before putting it in place; what a crash leaves
  // there is removed at the next Open.
  std::string ImportingPath(absl::string_view site_id) const;
  std::string SitesFolder() const;
  Database& catalogue() { return *catalogue_; }
  // The writes of every file of the directory fail as these say (tests only).
  WriteFaults& write_faults() { return *options_.database.faults; }
  // How the directory opens its files (not to be created when missing).
  Database::Options FileOptions() const;

 private:
  SiteDirectory(std::string path, Options options, std::unique_ptr<Database> catalogue, int lock_fd)
      : path_(std::move(path)), options_(std::move(options)), catalogue_(std::move(catalogue)), listed_(*catalogue_),
        lock_fd_(lock_fd) {}
  // A file of the sites folder named for the site: SITE_ID + suffix.
  std::string PathWith(absl::string_view site_id, absl::string_view suffix) const;
  // What a crash or an operator left in the sites folder.
  void Recover();
  void FinishDelete(const std::string& site_id, const std::string& file);
  void AdoptFound(const std::string& site_id, const std::string& file);
  absl::Status AdoptLocked(absl::string_view site_id);
  absl::Status Writable() const;

  const std::string path_;
  const Options options_;
  std::unique_ptr<Database> catalogue_;
  SiteRepository listed_;  // the catalogue's sites
  const int lock_fd_;      // holds the directory's lock; -1 when read only
  // Create, Delete and Adopt one at a time: each changes a file and its catalogue row together.
  std::mutex mutex_;
  bool Checked(absl::string_view site_id);
  void MarkChecked(absl::string_view site_id, bool checked);
  std::mutex checked_mutex_;         // guards checked_
  std::set<std::string> checked_;    // sites whose file passed its integrity check
};

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_SITE_DIRECTORY_H_
