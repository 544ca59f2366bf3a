#include "storage/site_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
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

constexpr absl::string_view kSitesFolder = "sites";
constexpr absl::string_view kCatalogueFile = "catalogue.semap";
constexpr absl::string_view kLockFile = "lock";
constexpr absl::string_view kSiteSuffix = ".semap";
// A site file being written before it is put in place, and one being removed: what a
// crash leaves of these is cleaned up at the next Open.
constexpr absl::string_view kCreatingSuffix = ".semap.creating";
constexpr absl::string_view kDeletingSuffix = ".semap.deleted";
constexpr absl::string_view kImportingSuffix = ".semap.importing";

absl::Status FileError(const std::error_code& error, absl::string_view what) {
  const std::string message = absl::StrCat(what, ": ", error.message());
  if (error == std::errc::no_space_on_device) return absl::ResourceExhaustedError(message);
  if (error == std::errc::permission_denied || error == std::errc::operation_not_permitted ||
      error == std::errc::read_only_file_system) {
    return absl::FailedPreconditionError(message);
  }
  return absl::InternalError(message);
}

// The site id a file of the sites folder stands for, if its name ends in `suffix`.
std::optional<std::string> SiteIdOf(const std::string& file_name, absl::string_view suffix) {
  if (!absl::EndsWith(file_name, suffix) || file_name.size() == suffix.size()) return std::nullopt;
  return file_name.substr(0, file_name.size() - suffix.size());
}

// The directory's lock, held for as long as the descriptor is open: two servers writing
// one directory would each take the other's files for their own.
absl::StatusOr<int> TakeLock(const std::string& directory) {
  const std::string path = absl::StrCat(directory, "/", kLockFile);
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return absl::FailedPreconditionError(absl::StrCat("opening ", path, ": ", std::strerror(errno)));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return absl::FailedPreconditionError(
        absl::StrCat(directory, " is in use by another semap-server (", path, " is locked); give each its own --data-dir"));
  }
  return fd;
}

}  // namespace

std::string SiteDirectory::SitesFolder() const { return absl::StrCat(path_, "/", kSitesFolder); }

std::string SiteDirectory::SiteFilePath(absl::string_view site_id) const {
  return PathWith(site_id, kSiteSuffix);
}

std::string SiteDirectory::ImportingPath(absl::string_view site_id) const {
  return PathWith(site_id, kImportingSuffix);
}

std::string SiteDirectory::PathWith(absl::string_view site_id, absl::string_view suffix) const {
  return absl::StrCat(SitesFolder(), "/", site_id, suffix);
}

Database::Options SiteDirectory::FileOptions() const {
  Database::Options options = options_.database;
  options.create_if_missing = false;
  options.read_only = options_.read_only;
  return options;
}

absl::StatusOr<std::unique_ptr<SiteDirectory>> SiteDirectory::Open(const std::string& path, Options options) {
  std::error_code error;
  if (fs::exists(path, error) && !fs::is_directory(path, error)) {
    return absl::FailedPreconditionError(absl::StrCat(
        path, " is a file, not a data directory; a database of an earlier semap (one file for all sites) is "
              "imported with --db FILE"));
  }
  if (!options.database.faults) options.database.faults = std::make_shared<WriteFaults>();
  const std::string catalogue_path = absl::StrCat(path, "/", kCatalogueFile);
  Database::Options catalogue_options = options.database;
  int lock_fd = -1;
  if (options.read_only) {
    if (!fs::exists(catalogue_path, error)) {
      return absl::NotFoundError(absl::StrCat(path, " holds no ", kCatalogueFile, ": not a data directory"));
    }
    catalogue_options.read_only = true;
  } else {
    fs::create_directories(absl::StrCat(path, "/", kSitesFolder), error);
    if (error) return FileError(error, absl::StrCat("creating the data directory ", path));
    absl::StatusOr<int> locked = TakeLock(path);
    if (!locked.ok()) return locked.status();
    lock_fd = *locked;
  }
  absl::StatusOr<std::unique_ptr<Database>> catalogue = Database::Open(catalogue_path, catalogue_options);
  if (!catalogue.ok()) {
    if (lock_fd >= 0) close(lock_fd);
    return catalogue.status();
  }
  std::unique_ptr<SiteDirectory> directory(
      new SiteDirectory(path, std::move(options), std::move(*catalogue), lock_fd));
  if (!directory->options_.read_only) directory->Recover();
  return directory;
}

SiteDirectory::~SiteDirectory() {
  catalogue_.reset();
  if (lock_fd_ >= 0) close(lock_fd_);
}

absl::Status SiteDirectory::Writable() const {
  if (!options_.read_only) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat(path_, " is open only to read"));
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
      FinishDelete(*id, file);
    } else if (SiteIdOf(name, kCreatingSuffix) || SiteIdOf(name, kImportingSuffix)) {
      RemoveDatabaseFile(file);  // never put in place: the site was not created
    } else if (std::optional<std::string> site = SiteIdOf(name, kSiteSuffix)) {
      AdoptFound(*site, file);
    }
  }
}

void SiteDirectory::FinishDelete(const std::string& site_id, const std::string& file) {
  // Renamed away by a Delete that stopped before unlisting it, unless the site has a file
  // again (created anew since): then only the old file is left to remove.
  std::error_code error;
  if (!fs::exists(SiteFilePath(site_id), error)) {
    if (absl::Status unlisted = listed_.Delete(site_id); !unlisted.ok() && !absl::IsNotFound(unlisted)) {
      std::cerr << "semap: finishing the deletion of site '" << site_id << "': " << unlisted << "\n";
      return;
    }
    RemoveDatabaseFile(SiteFilePath(site_id));  // the log the deleted file may have left
  }
  RemoveDatabaseFile(file);
}

void SiteDirectory::AdoptFound(const std::string& site_id, const std::string& file) {
  if (listed_.Get(site_id).ok()) return;
  if (absl::Status adopted = AdoptLocked(site_id); !adopted.ok()) {
    std::cerr << "semap: " << file << " is not a site this directory can list, and is left as it is: " << adopted
              << "\n";
  } else {
    std::cerr << "semap: site '" << site_id << "' found in " << file << " and listed\n";
  }
}

absl::Status SiteDirectory::Adopt(absl::string_view site_id) {
  if (absl::Status writable = Writable(); !writable.ok()) return writable;
  std::lock_guard<std::mutex> lock(mutex_);
  return AdoptLocked(site_id);
}

absl::Status SiteDirectory::AdoptLocked(absl::string_view site_id) {
  if (absl::Status valid = ValidateSiteId(site_id); !valid.ok()) return valid;
  const std::string path = SiteFilePath(site_id);
  absl::StatusOr<std::unique_ptr<Database>> file = Database::Open(path, FileOptions());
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
  if (absl::Status writable = Writable(); !writable.ok()) return writable;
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
  const std::string creating = PathWith(record.site_id, kCreatingSuffix);
  {
    absl::StatusOr<std::unique_ptr<Database>> file = Database::Open(creating, options_.database);
    absl::Status created = file.ok() ? SiteRepository(**file).Create(record) : file.status();
    if (!created.ok()) {
      if (file.ok()) file->reset();
      RemoveDatabaseFile(creating);
      return created;
    }
  }  // closed: its write-ahead log is folded into the file
  // Nothing of an earlier site of that id may be taken for this one's.
  RemoveDatabaseFile(path);
  RemoveDatabaseFile(PathWith(record.site_id, kDeletingSuffix));
  fs::rename(creating, path, error);
  if (error) return FileError(error, absl::StrCat("putting ", path, " in place"));
  if (absl::Status listed = listed_.Create(record); !listed.ok()) {
    RemoveDatabaseFile(path);
    return listed;
  }
  return absl::OkStatus();
}

absl::Status SiteDirectory::Delete(absl::string_view site_id) {
  if (absl::Status writable = Writable(); !writable.ok()) return writable;
  std::lock_guard<std::mutex> lock(mutex_);
  if (absl::StatusOr<SiteRecord> listed = listed_.Get(site_id); !listed.ok()) return listed.status();
  // Renamed first: a crash then leaves a file Open recognises as being deleted, never a
  // listed site without its file, nor an unlisted file that would be adopted again.
  const std::string path = SiteFilePath(site_id);
  const std::string deleting = PathWith(site_id, kDeletingSuffix);
  MarkChecked(site_id, false);  // a file of that id made later is checked afresh
  std::error_code error;
  const bool had_file = fs::exists(path, error);
  if (had_file) {
    fs::rename(path, deleting, error);
    if (error) return FileError(error, absl::StrCat("removing ", path));
  }
  if (absl::Status unlisted = listed_.Delete(site_id); !unlisted.ok()) {
    if (!had_file) return unlisted;
    fs::rename(deleting, path, error);  // still listed: it keeps its file
    if (!error) return unlisted;
    return absl::InternalError(absl::StrCat("site '", site_id, "' could not be unlisted (", unlisted.message(),
                                            ") nor its file ", deleting, " put back as ", path, " (", error.message(),
                                            "): put it back by hand, or the next start finishes deleting it"));
  }
  RemoveDatabaseFile(path);  // a log of the file left by a crash, now no one's
  RemoveDatabaseFile(deleting);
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
  Database::Options options = FileOptions();
  options.check_integrity = !Checked(site_id);
  absl::StatusOr<std::unique_ptr<Database>> db = Database::Open(path, options);
  if (!db.ok()) return db.status();
  auto file = std::make_unique<SiteFile>(std::move(*db));
  absl::StatusOr<SiteRecord> own = file->sites.Get(site_id);
  if (!own.ok()) {
    return absl::DataLossError(absl::StrCat(path, " does not hold site '", site_id, "': ", own.status().message()));
  }
  file->record = std::move(*own);
  if (options.check_integrity) MarkChecked(site_id, true);
  return file;
}

bool SiteDirectory::Checked(absl::string_view site_id) {
  std::lock_guard<std::mutex> lock(checked_mutex_);
  return checked_.count(std::string(site_id)) > 0;
}

void SiteDirectory::MarkChecked(absl::string_view site_id, bool checked) {
  std::lock_guard<std::mutex> lock(checked_mutex_);
  if (checked) {
    checked_.insert(std::string(site_id));
  } else {
    checked_.erase(std::string(site_id));
  }
}

absl::Status SiteDirectory::Backup(absl::string_view site_id, const std::string& destination) {
  absl::StatusOr<std::unique_ptr<SiteFile>> file = OpenSite(site_id);
  if (!file.ok()) return file.status();
  return (*file)->db->BackupTo(destination);
}

}  // namespace semap::storage
