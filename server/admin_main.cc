// semap-admin: a data directory's sites, looked after on the machine that holds them, while
// semap-server runs or not: it only reads them (docs/scaling.md).

#include <filesystem>
#include <iostream>

#include "absl/strings/str_format.h"
#include "flags/flag_set.h"
#include "storage/site_directory.h"

namespace {

const semap::flags::FlagSet& AdminFlags() {
  static const semap::flags::FlagSet* const kFlags = [] {
    auto* f = new semap::flags::FlagSet(
        "usage: semap-admin [options] COMMAND\n\n"
        "Reads a data directory, beside the semap-server that may be running on it.\n\n"
        "commands:\n"
        "  list               every site of the data directory: its file, its size, and\n"
        "                     whether the file opens and passes SQLite's quick check\n"
        "                     (exit status 1 if one does not)\n"
        "  backup SITE FILE   copies the site's file into FILE with SQLite's online\n"
        "                     backup: one consistent snapshot, while the server writes it.\n"
        "                     FILE is a site file: put in another data directory's sites/\n"
        "                     folder as SITE.semap, it is that server's site at its next start\n");
    f->Section("options").Add({"data-dir", "DIR", "the server's --data-dir", "./semap-data"});
    return f;
  }();
  return *kFlags;
}

constexpr double kBytesPerMebibyte = 1 << 20;

double Mebibytes(const std::string& path) {
  std::error_code error;
  const auto bytes = std::filesystem::file_size(path, error);
  return error ? 0.0 : static_cast<double>(bytes) / kBytesPerMebibyte;
}

int List(semap::storage::SiteDirectory& directory) {
  absl::StatusOr<std::vector<semap::storage::SiteRecord>> sites = directory.List();
  if (!sites.ok()) {
    std::cerr << "semap-admin: " << sites.status() << "\n";
    return 1;
  }
  int damaged = 0;
  for (const semap::storage::SiteRecord& site : *sites) {
    const std::string path = directory.SiteFilePath(site.site_id);
    absl::StatusOr<std::unique_ptr<semap::storage::SiteFile>> file = directory.OpenSite(site.site_id);
    damaged += !file.ok();
    std::cout << absl::StrFormat("%-24s %8.2f MiB  %s  %s\n", site.site_id, Mebibytes(path), path,
                                 file.ok() ? "ok" : file.status().ToString());
  }
  std::cout << sites->size() << " sites, " << damaged << " damaged" << std::endl;
  return damaged == 0 ? 0 : 1;
}

int Backup(semap::storage::SiteDirectory& directory, const std::string& site, const std::string& destination) {
  if (absl::Status backed_up = directory.Backup(site, destination); !backed_up.ok()) {
    std::cerr << "semap-admin: " << backed_up << "\n";
    return 1;
  }
  std::cout << "semap-admin: site '" << site << "' backed up into " << destination << " ("
            << absl::StrFormat("%.2f", Mebibytes(destination)) << " MiB)" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  absl::StatusOr<semap::flags::ParsedFlags> parsed = AdminFlags().Parse(std::vector<std::string>(argv + 1, argv + argc));
  if (!parsed.ok()) {
    std::cerr << "semap-admin: " << parsed.status().message() << "\n" << AdminFlags().Help();
    return 2;
  }
  if (parsed->help) {
    std::cout << AdminFlags().Help();
    return 0;
  }
  const std::vector<std::string>& words = parsed->positional;
  const bool listing = words.size() == 1 && words[0] == "list";
  const bool backing_up = words.size() == 3 && words[0] == "backup";
  if (!listing && !backing_up) {
    std::cerr << "semap-admin: give list, or backup SITE FILE\n" << AdminFlags().Help();
    return 2;
  }
  const std::string data_dir = parsed->Get("data-dir", "./semap-data");
  if (!std::filesystem::is_directory(data_dir)) {
    std::cerr << "semap-admin: " << data_dir << " is not a data directory\n";
    return 2;
  }
  // Only read: the server may be running on the directory, and its files are its own.
  semap::storage::SiteDirectory::Options reading;
  reading.read_only = true;
  absl::StatusOr<std::unique_ptr<semap::storage::SiteDirectory>> directory =
      semap::storage::SiteDirectory::Open(data_dir, reading);
  if (!directory.ok()) {
    std::cerr << "semap-admin: " << directory.status() << "\n";
    return 2;
  }
  return listing ? List(**directory) : Backup(**directory, words[1], words[2]);
}
