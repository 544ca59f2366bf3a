#ifndef SEMAP_STORAGE_SINGLE_FILE_IMPORT_H_
#define SEMAP_STORAGE_SINGLE_FILE_IMPORT_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "storage/site_directory.h"

namespace semap::storage {

// What importing a single-file database did.
struct ImportReport {
  bool already_imported = false;  // the catalogue records this file: nothing was done
  std::vector<std::string> sites_copied;
  std::vector<std::string> sites_already_there;  // copied by an import a crash cut short
  std::map<std::string, int64_t> rows_by_table;  // every site's rows, summed
  int64_t rows = 0;
};

// Moves a database of an earlier semap, which kept every site in one file, into a data
// directory: each site's rows of every table go to that site's own file, and the rows
// copied are counted against the source's, table by table. The source is opened read only
// and never changed: it is read from a copy migrated to this build's schema, made in the
// directory and removed afterwards. Every site's file is written aside first; only when
// every row of the source went to a site (else DATA_LOSS naming the table) and no site is
// already in the directory with other rows (else FAILED_PRECONDITION naming it) are they
// put in place, so an import that fails its checks leaves the directory as it was (one
// whose renames fail part way leaves the sites placed so far, finished at the next start). A site already there
// with the very same rows (an import a crash cut short) is taken as copied. The catalogue
// records the import, so that the next start does not repeat it. `progress` hears one line
// per site.
absl::StatusOr<ImportReport> ImportSingleFile(const std::string& source, SiteDirectory& directory,
                                              const std::function<void(const std::string&)>& progress = {});

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_SINGLE_FILE_IMPORT_H_
