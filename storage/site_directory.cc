#include "storage/site_directory.h"

#include <filesystem>
#include <iostream>
#include <optional>
#include <system_error>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/sensors/frame_validation.h"

namespace semap::storage {
namespace fs = std::filesystem;
namespace {

constexpr absl::string_view kSiteSuffix = ".semap";
// A site file being written before it is put in place, and one being removed: what a
// crash leaves of these is cleaned up at the next Open.
constexpr absl::string_view kCreatingSuffix = ".semap.creating";
constexpr absl::string_view kDeletingSuffix = ".semap.deleted";
constexpr absl::string_view kImportingSuffix = ".semap.importing";

absl::Status FileError(const std::error_code& error, absl::string_view what) {
  return absl::UnavailableError(absl::StrCat(what, ": ", error.message()));
}

// The site id a file of the sites folder stands for, if its name ends in `suffix`.
std::optional<std::string> SiteIdOf(const std::string& file_name, absl::string_view suffix) {
  if (!absl::EndsWith(file_name, suffix) || file_name.size() == suffix.size()) return std::nullopt;
  return file_name.substr(0, file_name.size() - suffix.size());
}

// SQLite's companions of a database file; gone once its last connection closed cleanly.
void RemoveCompanions(const std::string& path) {
  std::error_code ignored;
  fs::remove(path + "-wal", ignored);
  fs::remove(path + "-shm", ignored);
}

}  // namespace

std::string SiteFileName(absl::string_view site_id) { return absl::StrCat(site_id, kSiteSuffix); }

std::string SiteDirectory::SiteFilePath(absl::string_view site_id) const {
  return absl::StrCat(SitesFolder(), "/", SiteFileName(site_id));
}

absl::StatusOr<std::unique_ptr<SiteDirectory>> SiteDirectory::Open(const std::string& path, Options options) {
  std::error_code error;
  if (fs::exists(path, error) && !fs::is_directory(path, error)) {
    return absl::FailedPreconditionError(absl::StrCat(
        path, " is a file, not a data directory; a database of an earlier semap (one file for all sites) is "
              "imported with --db FILE"));
  }
  fs::create_directories(path + "/sites", error);
  if (error) return FileError(error, absl::StrCat("creating the data directory ", path));
  if (!options.database.faults) options.database.faults = std::make_shared<WriteFaults>();
  absl::StatusOr<std::unique_ptr<Database>> catalogue = Database::Open(path + "/catalogue.semap", options.database);
  if (!catalogue.ok()) return catalogue.status();
  std::unique_ptr<SiteDirectory> directory(new SiteDirectory(path, std::move(options), std::move(*catalogue)));
  directory->Recover();
  return directory;
}

void SiteDirectory::Recover() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::error_code error;
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(SitesFolder(), error)) {
    names.push_back(entry.path().filename().string());
  }
  if (error) std::cerr << "semap: reading " << SitesFolder() << ": " << error.message() << "\n";
  for (const std::string& name : names) {
    const std::string file = SitesFolder() + "/" + name;
    if (std::optional<std::string> id = SiteIdOf(name, kDeletingSuffix)) {
      // Renamed away by Delete, which stopped before unlisting it.
      if (absl::Status unlisted = listed_.Delete(*id); !unlisted.ok() && !absl::IsNotFound(unlisted)) {
        std::cerr << "semap: finishing the deletion of site '" << *id << "': " << unlisted << "\n";
        continue;
      }
      fs::remove(file, error);
      RemoveCompanions(file);
    } else if (SiteIdOf(name, kCreatingSuffix) || SiteIdOf(name, kImportingSuffix)) {
      fs::remove(file, error);  // never put in place: the site was not created
      RemoveCompanions(file);
    } else if (std::optional<std::string> site = SiteIdOf(name, kSiteSuffix)) {
      if (listed_.Get(*site).ok()) continue;
      if (absl::Status adopted = AdoptLocked(*site); !adopted.ok()) {
        std::cerr << "semap: " << file << " is not a site this directory can list, and is left as it is: "
                  << adopted << "\n";
      } else {
        std::cerr << "semap: site '" << *site << "' found in " << file << " and listed\n";
      }
    }
  }
}

absl::Status SiteDirectory::Adopt(absl::string_view site_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  return AdoptLocked(site_id);
}

absl::Status SiteDirectory::AdoptLocked(absl::string_view site_id) {
  if (absl::Status valid = ValidateSiteId(site_id); !valid.ok()) return valid;
  const std::string path = SiteFilePath(site_id);
  absl::StatusOr<std::unique_ptr<Database>> file = Database::Open(path, options_.database);
  if (!file.ok()) return file.status();
  absl::StatusOr<std::vector<SiteRecord>> records = SiteRepository(**file).List();
  if (!records.ok()) return records.status();
  if (records->size() != 1 || (*records)[0].site_id != site_id) {
    std::vector<std::string> ids;
    for (const SiteRecord& r : *records) ids.push_back("'" + r.site_id + "'");
    return absl::FailedPreconditionError(absl::StrCat(path, " should hold site '", site_id, "' alone but holds [",
                                                      absl::StrJoin(ids, ", "), "]"));
  }
  return listed_.Create((*records)[0]);
}

absl::Status SiteDirectory::Create(const SiteRecord& record) {
  if (absl::Status valid = ValidateSiteId(record.site_id); !valid.ok()) return valid;
  std::lock_guard<std::mutex> lock(mutex_);
  if (listed_.Get(record.site_id).ok()) {
    return absl::AlreadyExistsError(absl::StrCat("site '", record.site_id, "' already exists"));
  }
  const std::string path = SiteFilePath(record.site_id);
  std::error_code error;
  if (fs::exists(path, error)) {
    return absl::FailedPreconditionError(absl::StrCat(
        path, " is there but not listed (it could not be read when the server started); move it away to create the "
              "site afresh"));
  }
  // Written aside and renamed into place, so that a crash leaves a whole site file or none.
  const std::string creating = absl::StrCat(SitesFolder(), "/", record.site_id, kCreatingSuffix);
  {
    absl::StatusOr<std::unique_ptr<Database>> file = Database::Open(creating, options_.database);
    if (!file.ok()) {
      fs::remove(creating, error);
      RemoveCompanions(creating);
      return file.status();
    }
    if (absl::Status created = SiteRepository(**file).Create(record); !created.ok()) {
      file->reset();
      fs::remove(creating, error);
      RemoveCompanions(creating);
      return created;
    }
  }  // closed: its write-ahead log is folded into the file
  fs::rename(creating, path, error);
  if (error) return FileError(error, absl::StrCat("putting ", path, " in place"));
  if (absl::Status listed = listed_.Create(record); !listed.ok()) {
    fs::remove(path, error);
    return listed;
  }
  return absl::OkStatus();
}

absl::Status SiteDirectory::Delete(absl::string_view site_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (absl::StatusOr<SiteRecord> listed = listed_.Get(site_id); !listed.ok()) return listed.status();
  // Renamed first: a crash then leaves a file Open recognises as being deleted, never a
  // listed site without its file, nor an unlisted file that would be adopted again.
  const std::string path = SiteFilePath(site_id);
  const std::string deleting = absl::StrCat(SitesFolder(), "/", site_id, kDeletingSuffix);
  std::error_code error;
  if (fs::exists(path, error)) {
    RemoveCompanions(path);
    fs::rename(path, deleting, error);
    if (error) return FileError(error, absl::StrCat("removing ", path));
  }
  if (absl::Status unlisted = listed_.Delete(site_id); !unlisted.ok()) return unlisted;
  fs::remove(deleting, error);
  return absl::OkStatus();
}

absl::StatusOr<std::vector<SiteRecord>> SiteDirectory::List() { return listed_.List(); }

absl::StatusOr<std::unique_ptr<SiteFile>> SiteDirectory::OpenSite(absl::string_view site_id) {
  if (absl::StatusOr<SiteRecord> listed = listed_.Get(site_id); !listed.ok()) return listed.status();
  const std::string path = SiteFilePath(site_id);
  std::error_code error;
  if (!fs::exists(path, error)) {
    return absl::DataLossError(absl::StrCat("site '", site_id, "' is listed in ", catalogue_->path(),
                                            " but its file ", path, " is missing"));
  }
  absl::StatusOr<std::unique_ptr<Database>> db = Database::Open(path, options_.database);
  if (!db.ok()) return db.status();
  auto file = std::make_unique<SiteFile>(std::move(*db));
  if (absl::StatusOr<SiteRecord> own = file->sites.Get(site_id); !own.ok()) {
    return absl::DataLossError(absl::StrCat(path, " does not hold site '", site_id, "': ", own.status().message()));
  }
  return file;
}

absl::Status SiteDirectory::Backup(absl::string_view site_id, const std::string& destination) {
  absl::StatusOr<std::unique_ptr<SiteFile>> file = OpenSite(site_id);
  if (!file.ok()) return file.status();
  return (*file)->db->BackupTo(destination);
}

}  // namespace semap::storage
