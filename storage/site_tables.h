#ifndef SEMAP_STORAGE_SITE_TABLES_H_
#define SEMAP_STORAGE_SITE_TABLES_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "storage/database.h"

namespace semap::storage {

// A table of the schema that holds sites' data, and how one site's rows are chosen from it.
struct SiteTable {
  std::string name;
  std::vector<std::string> columns;
  std::string filter;       // SQL condition on a row of `src`
  bool by_site_id = false;  // the filter is the site_id column's, with the id bound as ?1
};

using RowCounts = std::map<std::string, int64_t>;  // table -> rows

// The tables of `db`'s schema that hold sites' data, each after the tables it refers to:
// a table with a site_id column is chosen by it, any other through a foreign key into a
// table already copied (a dictionary's words by their dictionary, an edge by its
// observation). INTERNAL for a table that says of no row which site it belongs to.
absl::StatusOr<std::vector<SiteTable>> SiteTables(Database& db);

// Every table's rows in `db`'s schema `schema` ("main", or an attached one).
absl::StatusOr<RowCounts> CountTables(Database& db, const std::string& schema, const std::vector<SiteTable>& tables);

// Writes one site's rows of the database file `source` into a new database at `target`,
// in one transaction; the rows `target` then holds.
absl::StatusOr<RowCounts> CopySiteRows(const std::string& source, const std::string& site_id,
                                       const std::vector<SiteTable>& tables, const std::string& target,
                                       const Database::Options& options);

// Whether the database files hold the same rows, table by table (in any order).
absl::StatusOr<bool> SameRows(const std::string& first, const std::string& second,
                              const std::vector<SiteTable>& tables, const Database::Options& options);

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_SITE_TABLES_H_
