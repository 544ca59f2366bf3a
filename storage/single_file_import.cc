#include "storage/single_file_import.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace semap::storage {
namespace fs = std::filesystem;
namespace {

// A table of a site's data, and how to choose one site's rows from it.
struct SiteTable {
  std::string name;
  std::vector<std::string> columns;
  std::string filter;  // SQL condition on src's rows
  bool by_site_id = false;  // the filter is the site_id column's, with the id bound as ?1
};

// Tables that are not a site's data: the schema's own record, the catalogue's imports.
bool IsSiteData(const std::string& table) {
  return table != "schema_version" && table != "imports" && table.rfind("sqlite_", 0) != 0;
}

absl::StatusOr<std::vector<std::string>> Column(Database& db, const std::string& sql, const std::string& bound) {
  std::vector<std::string> values;
  absl::Status status = db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> query = db.Prepare(sql);
    if (!query.ok()) return query.status();
    if (!bound.empty()) query->Bind(1, bound);
    return EachRow(*query, [&]() {
      values.push_back(query->ColumnText(0));
      return absl::OkStatus();
    });
  });
  if (!status.ok()) return status;
  return values;
}

struct ForeignKey {
  std::string parent, from, to;
};

absl::StatusOr<std::vector<ForeignKey>> ForeignKeys(Database& db, const std::string& table) {
  std::vector<ForeignKey> keys;
  absl::Status status = db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> query =
        db.Prepare("SELECT \"table\", \"from\", coalesce(\"to\", '') FROM pragma_foreign_key_list(?)");
    if (!query.ok()) return query.status();
    query->Bind(1, table);
    return EachRow(*query, [&]() {
      keys.push_back({query->ColumnText(0), query->ColumnText(1), query->ColumnText(2)});
      return absl::OkStatus();
    });
  });
  if (!status.ok()) return status;
  return keys;
}

// The tables of `db`'s schema that hold sites' data, each after the tables it refers to:
// a table with a site_id column is chosen by it, any other through a foreign key into a
// table already copied (a dictionary's words by its dictionary, an edge by its observation).
absl::StatusOr<std::vector<SiteTable>> SiteTables(Database& db) {
  absl::StatusOr<std::vector<std::string>> names =
      Column(db, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name", "");
  if (!names.ok()) return names.status();
  std::vector<std::string> pending;
  std::copy_if(names->begin(), names->end(), std::back_inserter(pending), IsSiteData);
  std::vector<SiteTable> ordered;
  auto done = [&](const std::string& table) {
    return std::any_of(ordered.begin(), ordered.end(), [&](const SiteTable& t) { return t.name == table; });
  };
  while (!pending.empty()) {
    const std::size_t before = pending.size();
    for (auto it = pending.begin(); it != pending.end();) {
      absl::StatusOr<std::vector<std::string>> columns = Column(db, "SELECT name FROM pragma_table_info(?)", *it);
      absl::StatusOr<std::vector<ForeignKey>> keys = ForeignKeys(db, *it);
      if (!columns.ok()) return columns.status();
      if (!keys.ok()) return keys.status();
      const bool parents_done = std::all_of(keys->begin(), keys->end(), [&](const ForeignKey& k) {
        return k.parent == *it || done(k.parent);
      });
      if (!parents_done) {
        ++it;
        continue;
      }
      SiteTable table{*it, *columns, "", false};
      if (std::find(columns->begin(), columns->end(), "site_id") != columns->end()) {
        table.filter = "site_id = ?1";
        table.by_site_id = true;
      } else if (auto key = std::find_if(keys->begin(), keys->end(), [&](const ForeignKey& k) { return k.parent != *it; });
                 key != keys->end() && !key->to.empty()) {
        table.filter = absl::StrCat("\"", key->from, "\" IN (SELECT \"", key->to, "\" FROM main.\"", key->parent, "\")");
      } else {
        return absl::InternalError(absl::StrCat("table '", *it, "' says of no row which site it belongs to"));
      }
      ordered.push_back(std::move(table));
      it = pending.erase(it);
    }
    if (pending.size() == before) {
      return absl::InternalError(absl::StrCat("the tables [", absl::StrJoin(pending, ", "), "] refer to each other"));
    }
  }
  return ordered;
}

absl::StatusOr<int64_t> CountRows(Database& db, const std::string& schema, const std::string& table) {
  absl::StatusOr<std::vector<std::string>> count =
      Column(db, absl::StrCat("SELECT count(*) FROM ", schema, ".\"", table, "\""), "");
  if (!count.ok()) return count.status();
  return std::stoll(count->at(0));
}

using RowCounts = std::map<std::string, int64_t>;

absl::StatusOr<RowCounts> CountTables(Database& db, const std::string& schema, const std::vector<SiteTable>& tables) {
  RowCounts counts;
  for (const SiteTable& table : tables) {
    absl::StatusOr<int64_t> rows = CountRows(db, schema, table.name);
    if (!rows.ok()) return rows.status();
    counts[table.name] = *rows;
  }
  return counts;
}

// Writes one site's rows of the migrated copy into a new file at `target`.
absl::StatusOr<RowCounts> CopySite(const std::string& copy, const std::string& site_id,
                                   const std::vector<SiteTable>& tables, const std::string& target,
                                   const Database::Options& options) {
  absl::StatusOr<std::unique_ptr<Database>> opened = Database::Open(target, options);
  if (!opened.ok()) return opened.status();
  Database& db = **opened;
  absl::StatusOr<Statement> attach = db.Prepare("ATTACH DATABASE ? AS src");
  if (!attach.ok()) return attach.status();
  if (absl::Status attached = attach->Bind(1, copy).Run(); !attached.ok()) return attached;
  absl::Status copied = db.WriteTransaction([&]() -> absl::Status {
    for (const SiteTable& table : tables) {
      const std::string columns = absl::StrCat("\"", absl::StrJoin(table.columns, "\", \""), "\"");
      absl::StatusOr<Statement> insert = db.Prepare(absl::StrCat("INSERT INTO main.\"", table.name, "\" (", columns,
                                                                 ") SELECT ", columns, " FROM src.\"", table.name,
                                                                 "\" WHERE ", table.filter));
      if (!insert.ok()) return insert.status();
      if (table.by_site_id) insert->Bind(1, site_id);
      if (absl::Status s = insert->Run(); !s.ok()) {
        return absl::Status(s.code(), absl::StrCat("copying table ", table.name, ": ", s.message()));
      }
    }
    return absl::OkStatus();
  });
  if (!copied.ok()) return copied;
  if (absl::Status detached = db.Execute("DETACH DATABASE src"); !detached.ok()) return detached;
  return CountTables(db, "main", tables);
}

int64_t Sum(const RowCounts& counts) {
  int64_t total = 0;
  for (const auto& [table, rows] : counts) total += rows;
  return total;
}

absl::StatusOr<bool> WasImported(Database& catalogue, const std::string& key) {
  absl::StatusOr<std::vector<std::string>> found =
      Column(catalogue, "SELECT source FROM imports WHERE source = ?", key);
  if (!found.ok()) return found.status();
  return !found->empty();
}

absl::Status RecordImport(Database& catalogue, const std::string& key, const ImportReport& report) {
  return catalogue.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> insert =
        catalogue.Prepare("INSERT INTO imports (source, imported_at, sites, rows) VALUES (?, ?, ?, ?)");
    if (!insert.ok()) return insert.status();
    const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    return insert->Bind(1, key)
        .Bind(2, now)
        .Bind(3, static_cast<int64_t>(report.sites_copied.size() + report.sites_already_there.size()))
        .Bind(4, report.rows)
        .Run();
  });
}

// The source, read only and checked, copied whole into `copy` and migrated there.
absl::Status MigratedCopy(const std::string& source, const std::string& copy) {
  Database::Options read_only;
  read_only.read_only = true;
  absl::StatusOr<std::unique_ptr<Database>> original = Database::Open(source, read_only);
  if (!original.ok()) return original.status();
  std::error_code ignored;
  fs::remove(copy, ignored);
  if (absl::Status backed_up = (*original)->BackupTo(copy); !backed_up.ok()) return backed_up;
  absl::StatusOr<std::unique_ptr<Database>> migrated = Database::Open(copy);
  return migrated.ok() ? absl::OkStatus() : migrated.status();
}

}  // namespace

namespace {

// Puts one site's freshly copied file in place, or checks it against the one already there.
absl::Status PlaceSite(SiteDirectory& directory, const std::string& site_id, const std::string& importing,
                       const RowCounts& copied, const std::vector<SiteTable>& tables, ImportReport& report) {
  const std::string path = directory.SiteFilePath(site_id);
  std::error_code error;
  if (!fs::exists(path, error)) {
    fs::rename(importing, path, error);
    if (error) return absl::UnavailableError(absl::StrCat("putting ", path, " in place: ", error.message()));
    if (absl::Status listed = directory.Adopt(site_id); !listed.ok()) return listed;
    report.sites_copied.push_back(site_id);
    return absl::OkStatus();
  }
  fs::remove(importing, error);
  absl::StatusOr<std::unique_ptr<Database>> existing = Database::Open(path, directory.database_options());
  if (!existing.ok()) return existing.status();
  absl::StatusOr<RowCounts> there = CountTables(**existing, "main", tables);
  if (!there.ok()) return there.status();
  if (*there != copied) {
    return absl::FailedPreconditionError(absl::StrCat(
        "site '", site_id, "' is already in ", path, " with other contents than the database being imported; move "
        "one of them away"));
  }
  if (absl::Status listed = directory.Adopt(site_id); !listed.ok() && !absl::IsAlreadyExists(listed)) return listed;
  report.sites_already_there.push_back(site_id);
  return absl::OkStatus();
}

// Every row of the source must have gone to one site.
absl::Status CheckNothingLeftBehind(const RowCounts& source, const RowCounts& copied, const std::string& file) {
  for (const auto& [table, rows] : source) {
    const auto it = copied.find(table);
    const int64_t moved = it == copied.end() ? 0 : it->second;
    if (moved != rows) {
      return absl::DataLossError(absl::StrCat("table ", table, " of ", file, " has ", rows, " rows but its sites' "
                                              "files received ", moved, "; the import is not recorded"));
    }
  }
  return absl::OkStatus();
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
  const std::string copy = directory.path() + "/import-in-progress.semap.tmp";
  if (absl::Status made = MigratedCopy(source, copy); !made.ok()) return made;
  absl::StatusOr<std::unique_ptr<Database>> opened = Database::Open(copy);
  if (!opened.ok()) return opened.status();
  absl::StatusOr<std::vector<SiteTable>> tables = SiteTables(**opened);
  if (!tables.ok()) return tables.status();
  absl::StatusOr<std::vector<SiteRecord>> sites = SiteRepository(**opened).List();
  if (!sites.ok()) return sites.status();
  absl::StatusOr<RowCounts> in_source = CountTables(**opened, "main", *tables);
  if (!in_source.ok()) return in_source.status();
  opened->reset();
  for (const SiteRecord& site : *sites) {
    const std::string importing = directory.SitesFolder() + "/" + site.site_id + ".semap.importing";
    fs::remove(importing, error);
    absl::StatusOr<RowCounts> copied = CopySite(copy, site.site_id, *tables, importing, directory.database_options());
    if (!copied.ok()) return copied.status();
    if (absl::Status placed = PlaceSite(directory, site.site_id, importing, *copied, *tables, report); !placed.ok()) {
      return placed;
    }
    for (const auto& [table, rows] : *copied) report.rows_by_table[table] += rows;
    if (progress) progress(absl::StrCat("site '", site.site_id, "': ", Sum(*copied), " rows into ",
                                        directory.SiteFilePath(site.site_id)));
  }
  report.rows = Sum(report.rows_by_table);
  if (absl::Status whole = CheckNothingLeftBehind(*in_source, report.rows_by_table, source); !whole.ok()) return whole;
  if (absl::Status recorded = RecordImport(directory.catalogue(), key, report); !recorded.ok()) return recorded;
  for (const std::string& file : {copy, copy + "-wal", copy + "-shm"}) fs::remove(file, error);
  return report;
}

}  // namespace semap::storage
