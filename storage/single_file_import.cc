#include "storage/single_file_import.h"

#include <filesystem>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "storage/migrations.h"
#include "storage/site_tables.h"

namespace semap::storage {
namespace fs = std::filesystem;
namespace {

// Where the source's migrated copy is made, inside the data directory.
constexpr absl::string_view kCopyFile = "import-in-progress.semap.tmp";

int64_t Sum(const RowCounts& counts) {
  int64_t total = 0;
  for (const auto& [table, rows] : counts) total += rows;
  return total;
}

absl::StatusOr<bool> WasImported(Database& catalogue, const std::string& key) {
  bool found = false;
  absl::Status status = catalogue.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> query = catalogue.Prepare("SELECT 1 FROM imports WHERE source = ?");
    if (!query.ok()) return query.status();
    absl::StatusOr<bool> row = query->Bind(1, key).Step();
    if (!row.ok()) return row.status();
    found = *row;
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return found;
}

absl::Status RecordImport(Database& catalogue, const std::string& key, const ImportReport& report) {
  return catalogue.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> insert =
        catalogue.Prepare("INSERT INTO imports (source, imported_at, sites, rows) VALUES (?, ?, ?, ?)");
    if (!insert.ok()) return insert.status();
    return insert->Bind(1, key)
        .Bind(2, UnixNow())
        .Bind(3, static_cast<int64_t>(report.sites_copied.size() + report.sites_already_there.size()))
        .Bind(4, report.rows)
        .Run();
  });
}

// The source, read only and checked, copied whole into `copy` and migrated there.
absl::StatusOr<std::unique_ptr<Database>> MigratedCopy(const std::string& source, const std::string& copy) {
  Database::Options read_only;
  read_only.read_only = true;
  absl::StatusOr<std::unique_ptr<Database>> original = Database::Open(source, read_only);
  if (!original.ok()) return original.status();
  RemoveDatabaseFile(copy);
  if (absl::Status backed_up = (*original)->BackupTo(copy); !backed_up.ok()) return backed_up;
  return Database::Open(copy);
}

// What the migrated copy holds.
struct Inventory {
  std::vector<SiteTable> tables;
  std::vector<SiteRecord> sites;
  RowCounts rows;
};

// Reads the inventory of the copy, and closes it: each site's copying attaches it anew.
absl::StatusOr<Inventory> Take(std::unique_ptr<Database> copy) {
  Inventory inventory;
  absl::StatusOr<std::vector<SiteTable>> tables = SiteTables(*copy);
  if (!tables.ok()) return tables.status();
  inventory.tables = std::move(*tables);
  absl::StatusOr<std::vector<SiteRecord>> sites = SiteRepository(*copy).List();
  if (!sites.ok()) return sites.status();
  inventory.sites = std::move(*sites);
  absl::StatusOr<RowCounts> rows = CountTables(*copy, "main", inventory.tables);
  if (!rows.ok()) return rows.status();
  inventory.rows = std::move(*rows);
  return inventory;
}

// A site's file written aside, not yet in place.
struct Staged {
  std::string site_id;
  std::string file;
  bool already_there = false;  // the directory holds the same rows for the site already
};

// Writes every site's file aside and checks it against the directory before anything is
// put in place: a site already there with other rows refuses the whole import.
absl::StatusOr<std::vector<Staged>> StageSites(const std::string& copy, const Inventory& inventory,
                                               SiteDirectory& directory, ImportReport& report) {
  std::vector<Staged> staged;
  auto remove_staged = [&] {
    for (const Staged& s : staged) RemoveDatabaseFile(s.file);
  };
  Database::Options writing = directory.FileOptions();
  writing.create_if_missing = true;
  for (const SiteRecord& site : inventory.sites) {
    Staged one{site.site_id, directory.ImportingPath(site.site_id), false};
    RemoveDatabaseFile(one.file);
    staged.push_back(one);
    absl::StatusOr<RowCounts> rows = CopySiteRows(copy, site.site_id, inventory.tables, one.file, writing);
    absl::StatusOr<bool> same = true;
    std::error_code error;
    if (rows.ok() && fs::exists(directory.SiteFilePath(site.site_id), error)) {
      same = SameRows(one.file, directory.SiteFilePath(site.site_id), inventory.tables, directory.FileOptions());
      if (same.ok() && !*same) {
        same = absl::FailedPreconditionError(absl::StrCat(
            "site '", site.site_id, "' is already in ", directory.SiteFilePath(site.site_id),
            " with other contents than the database being imported; move one of them away"));
      }
      staged.back().already_there = true;
    }
    if (!rows.ok() || !same.ok()) {
      remove_staged();
      return rows.ok() ? same.status() : rows.status();
    }
    for (const auto& [table, count] : *rows) report.rows_by_table[table] += count;
  }
  return staged;
}

// Every row of the source must have gone to one site.
absl::Status CheckNothingLeftBehind(const RowCounts& source, const RowCounts& copied, const std::string& file) {
  for (const auto& [table, rows] : source) {
    const auto it = copied.find(table);
    const int64_t moved = it == copied.end() ? 0 : it->second;
    if (moved != rows) {
      return absl::DataLossError(absl::StrCat("table ", table, " of ", file, " has ", rows, " rows but its sites' "
                                              "files received ", moved, "; nothing was imported"));
    }
  }
  return absl::OkStatus();
}

absl::Status PlaceSites(const std::vector<Staged>& staged, SiteDirectory& directory, ImportReport& report,
                        const std::function<void(const std::string&)>& progress) {
  for (const Staged& site : staged) {
    if (site.already_there) {
      RemoveDatabaseFile(site.file);
      report.sites_already_there.push_back(site.site_id);
    } else {
      std::error_code error;
      RemoveDatabaseFile(directory.SiteFilePath(site.site_id));  // a log a crash left there is no one's
      fs::rename(site.file, directory.SiteFilePath(site.site_id), error);
      if (error) {
        return absl::InternalError(
            absl::StrCat("putting ", directory.SiteFilePath(site.site_id), " in place: ", error.message()));
      }
      report.sites_copied.push_back(site.site_id);
    }
    if (absl::Status listed = directory.Adopt(site.site_id); !listed.ok() && !absl::IsAlreadyExists(listed)) {
      return listed;
    }
    if (progress) {
      progress(absl::StrCat("site '", site.site_id, "' into ", directory.SiteFilePath(site.site_id),
                            site.already_there ? " (there already, the same rows)" : ""));
    }
  }
  return absl::OkStatus();
}

// Everything after the migrated copy is made: the caller removes the copy however it ends.
absl::Status ImportCopy(const std::string& copy, std::unique_ptr<Database> migrated, const std::string& source,
                        SiteDirectory& directory, ImportReport& report,
                        const std::function<void(const std::string&)>& progress) {
  absl::StatusOr<Inventory> inventory = Take(std::move(migrated));
  if (!inventory.ok()) return inventory.status();
  absl::StatusOr<std::vector<Staged>> staged = StageSites(copy, *inventory, directory, report);
  if (!staged.ok()) return staged.status();
  if (absl::Status whole = CheckNothingLeftBehind(inventory->rows, report.rows_by_table, source); !whole.ok()) {
    for (const Staged& site : *staged) RemoveDatabaseFile(site.file);
    return whole;
  }
  return PlaceSites(*staged, directory, report, progress);
}

}  // namespace

absl::StatusOr<ImportReport> ImportSingleFile(const std::string& source, SiteDirectory& directory,
                                              const std::function<void(const std::string&)>& progress) {
  std::error_code error;
  if (!fs::is_regular_file(source, error)) {
    return absl::NotFoundError(absl::StrCat(source, " does not exist or is not a file; nothing to import"));
  }
  const std::string key = fs::absolute(source, error).lexically_normal().string();
  ImportReport report;
  absl::StatusOr<bool> imported = WasImported(directory.catalogue(), key);
  if (!imported.ok()) return imported.status();
  if (*imported) {
    report.already_imported = true;
    return report;
  }
  const std::string copy = absl::StrCat(directory.path(), "/", kCopyFile);
  absl::StatusOr<std::unique_ptr<Database>> migrated = MigratedCopy(source, copy);
  absl::Status done = migrated.ok() ? ImportCopy(copy, std::move(*migrated), source, directory, report, progress)
                                    : migrated.status();
  report.rows = Sum(report.rows_by_table);
  if (done.ok()) done = RecordImport(directory.catalogue(), key, report);
  RemoveDatabaseFile(copy);
  if (!done.ok()) return done;
  return report;
}

}  // namespace semap::storage
