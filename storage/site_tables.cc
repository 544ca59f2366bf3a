#include "storage/site_tables.h"

#include <algorithm>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace semap::storage {
namespace {

// Tables that are not a site's data: the schema's own record, the catalogue's imports.
bool IsSiteData(const std::string& table) {
  return table != "schema_version" && table != "imports" && table.rfind("sqlite_", 0) != 0;
}

// The first column of every row `sql` gives, `bound` bound as ?1 if not empty.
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

std::string Quoted(const std::string& name) { return absl::StrCat("\"", name, "\""); }

// How one site's rows of `table` are chosen, once every table it refers to is copied.
absl::StatusOr<SiteTable> ChooseRows(const std::string& table, const std::vector<std::string>& columns,
                                     const std::vector<ForeignKey>& keys) {
  SiteTable chosen{table, columns, "", false};
  if (std::find(columns.begin(), columns.end(), "site_id") != columns.end()) {
    chosen.filter = "site_id = ?1";
    chosen.by_site_id = true;
    return chosen;
  }
  const auto key = std::find_if(keys.begin(), keys.end(), [&](const ForeignKey& k) { return k.parent != table; });
  if (key == keys.end() || key->to.empty()) {
    return absl::InternalError(absl::StrCat("table '", table, "' says of no row which site it belongs to"));
  }
  chosen.filter = absl::StrCat(Quoted(key->from), " IN (SELECT ", Quoted(key->to), " FROM main.", Quoted(key->parent), ")");
  return chosen;
}

}  // namespace

absl::StatusOr<std::vector<SiteTable>> SiteTables(Database& db) {
  absl::StatusOr<std::vector<std::string>> names =
      Column(db, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name", "");
  if (!names.ok()) return names.status();
  struct Schema {
    std::vector<std::string> columns;
    std::vector<ForeignKey> keys;
  };
  std::map<std::string, Schema> pending;  // the tables not yet ordered
  for (const std::string& name : *names) {
    if (!IsSiteData(name)) continue;
    absl::StatusOr<std::vector<std::string>> columns = Column(db, "SELECT name FROM pragma_table_info(?)", name);
    if (!columns.ok()) return columns.status();
    absl::StatusOr<std::vector<ForeignKey>> keys = ForeignKeys(db, name);
    if (!keys.ok()) return keys.status();
    pending[name] = {std::move(*columns), std::move(*keys)};
  }
  std::vector<SiteTable> ordered;
  while (!pending.empty()) {
    const std::size_t before = pending.size();
    for (auto it = pending.begin(); it != pending.end();) {
      const auto& [name, schema] = *it;
      if (std::any_of(schema.keys.begin(), schema.keys.end(),
                      [&](const ForeignKey& k) { return k.parent != name && pending.count(k.parent) > 0; })) {
        ++it;  // refers to a table not yet ordered
        continue;
      }
      absl::StatusOr<SiteTable> table = ChooseRows(name, schema.columns, schema.keys);
      if (!table.ok()) return table.status();
      ordered.push_back(std::move(*table));
      it = pending.erase(it);
    }
    if (pending.size() == before) {
      std::vector<std::string> left;
      for (const auto& [name, schema] : pending) left.push_back(name);
      return absl::InternalError(absl::StrCat("the tables [", absl::StrJoin(left, ", "), "] refer to each other"));
    }
  }
  return ordered;
}

absl::StatusOr<RowCounts> CountTables(Database& db, const std::string& schema, const std::vector<SiteTable>& tables) {
  RowCounts counts;
  for (const SiteTable& table : tables) {
    absl::StatusOr<std::vector<std::string>> count =
        Column(db, absl::StrCat("SELECT count(*) FROM ", schema, ".", Quoted(table.name)), "");
    if (!count.ok()) return count.status();
    counts[table.name] = std::stoll(count->at(0));
  }
  return counts;
}

namespace {

absl::Status Attach(Database& db, const std::string& file, const std::string& schema) {
  absl::StatusOr<Statement> attach = db.Prepare(absl::StrCat("ATTACH DATABASE ? AS ", schema));
  if (!attach.ok()) return attach.status();
  return attach->Bind(1, file).Run();
}

std::string ColumnList(const SiteTable& table) {
  std::vector<std::string> quoted;
  for (const std::string& column : table.columns) quoted.push_back(Quoted(column));
  return absl::StrJoin(quoted, ", ");
}

}  // namespace

absl::StatusOr<RowCounts> CopySiteRows(const std::string& source, const std::string& site_id,
                                       const std::vector<SiteTable>& tables, const std::string& target,
                                       const Database::Options& options) {
  absl::StatusOr<std::unique_ptr<Database>> opened = Database::Open(target, options);
  if (!opened.ok()) return opened.status();
  Database& db = **opened;
  if (absl::Status attached = Attach(db, source, "src"); !attached.ok()) return attached;
  absl::Status copied = db.WriteTransaction([&]() -> absl::Status {
    for (const SiteTable& table : tables) {
      const std::string columns = ColumnList(table);
      absl::StatusOr<Statement> insert = db.Prepare(absl::StrCat("INSERT INTO main.", Quoted(table.name), " (", columns,
                                                                 ") SELECT ", columns, " FROM src.", Quoted(table.name),
                                                                 " WHERE ", table.filter));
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

absl::StatusOr<bool> SameRows(const std::string& first, const std::string& second,
                              const std::vector<SiteTable>& tables, const Database::Options& options) {
  Database::Options reading = options;
  reading.read_only = true;
  absl::StatusOr<std::unique_ptr<Database>> opened = Database::Open(first, reading);
  if (!opened.ok()) return opened.status();
  Database& db = **opened;
  if (absl::Status attached = Attach(db, second, "other"); !attached.ok()) return attached;
  for (const SiteTable& table : tables) {
    const std::string columns = ColumnList(table), name = Quoted(table.name);
    const std::string differing =
        absl::StrCat("SELECT count(*) FROM (SELECT ", columns, " FROM main.", name, " EXCEPT SELECT ", columns,
                     " FROM other.", name, ") UNION ALL SELECT count(*) FROM (SELECT ", columns, " FROM other.", name,
                     " EXCEPT SELECT ", columns, " FROM main.", name, ")");
    absl::StatusOr<std::vector<std::string>> counts = Column(db, differing, "");
    if (!counts.ok()) return counts.status();
    for (const std::string& count : *counts) {
      if (count != "0") return false;
    }
  }
  absl::StatusOr<RowCounts> here = CountTables(db, "main", tables), there = CountTables(db, "other", tables);
  if (!here.ok()) return here.status();
  if (!there.ok()) return there.status();
  return *here == *there;  // EXCEPT compares sets: the counts catch a row held twice
}

}  // namespace semap::storage
