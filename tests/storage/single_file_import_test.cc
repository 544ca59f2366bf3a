#include "storage/single_file_import.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/memory/object_memory.h"
#include "tests/support/temp_dir.h"

namespace semap::storage {
namespace {

using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;
namespace fs = std::filesystem;

// Made by semap at cf788d2, the last commit that kept every site in one file
// (tests/fixtures/README.md says how).
const std::string kFixture = std::string(SEMAP_TEST_FIXTURES) + "/single-file-cf788d2.db";

int64_t Count(Database& db, const std::string& sql) {
  int64_t count = -1;
  EXPECT_TRUE(db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> query = db.Prepare(sql);
    if (!query.ok()) return query.status();
    absl::StatusOr<bool> row = query->Step();
    if (!row.ok()) return row.status();
    count = query->ColumnInt(0);
    return absl::OkStatus();
  }).ok());
  return count;
}

std::vector<std::string> DataTables(Database& db) {
  std::vector<std::string> tables;
  EXPECT_TRUE(db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> query = db.Prepare(
        "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT IN ('schema_version', 'imports') "
        "AND name NOT LIKE 'sqlite_%'");
    if (!query.ok()) return query.status();
    return EachRow(*query, [&]() {
      tables.push_back(query->ColumnText(0));
      return absl::OkStatus();
    });
  }).ok());
  return tables;
}

// The fixture copied where a test may import it (the import must leave it as it was).
std::string CopyOfFixture(const testing::TempDir& dir) {
  const std::string path = dir.File("semap.db");
  fs::copy_file(kFixture, path);
  return path;
}

TEST(SingleFileImport, ADatabaseOfTheLastSingleFileBuildMovesIntoOneFilePerSiteLosingNoRow) {
  testing::TempDir dir;
  const std::string source = CopyOfFixture(dir);
  const std::string before = testing::ReadFileBytes(source);
  auto directory = SiteDirectory::Open(dir.File("data"));
  ASSERT_TRUE(directory.ok()) << directory.status();
  std::vector<std::string> progress;
  absl::StatusOr<ImportReport> report =
      ImportSingleFile(source, **directory, [&](const std::string& line) { progress.push_back(line); });
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_THAT(report->sites_copied, UnorderedElementsAre("house", "room", "office-2"));
  EXPECT_EQ(progress.size(), 3u);
  EXPECT_EQ(testing::ReadFileBytes(source), before) << "the imported file was changed";

  // Counted independently of the import: every table's rows in the source, against the
  // rows of the three site files, each holding only its own site's.
  Database::Options read_only;
  read_only.read_only = true;
  auto original = Database::Open(source, read_only);
  ASSERT_TRUE(original.ok()) << original.status();
  int64_t source_rows = 0;
  for (const std::string& table : DataTables(**original)) {
    const int64_t in_source = Count(**original, "SELECT count(*) FROM " + table);
    source_rows += in_source;
    int64_t in_sites = 0;
    for (const std::string site : {"house", "room", "office-2"}) {
      auto file = (*directory)->OpenSite(site);
      ASSERT_TRUE(file.ok()) << file.status();
      in_sites += Count(*(*file)->db, "SELECT count(*) FROM " + table);
      if (Count(*(*file)->db, "SELECT count(*) FROM pragma_table_info('" + table + "') WHERE name = 'site_id'") == 1) {
        EXPECT_EQ(Count(*(*file)->db, "SELECT count(*) FROM " + table + " WHERE site_id != '" + site + "'"), 0)
            << table << " of " << site << "'s file holds another site's rows";
      }
    }
    EXPECT_EQ(in_sites, in_source) << "table " << table;
  }
  EXPECT_GT(source_rows, 500) << "the fixture holds 1008 rows: three sites, two days of the house";
  EXPECT_EQ(report->rows, source_rows);

  // And the repositories read the house back as it was.
  auto house = (*directory)->OpenSite("house");
  ASSERT_TRUE(house.ok());
  ObjectMemory objects{ObjectMemory::Options{}};
  ASSERT_TRUE((*house)->objects.Load("house", objects).ok());
  EXPECT_EQ(static_cast<int64_t>(objects.objects().size()),
            Count(**original, "SELECT count(*) FROM objects WHERE site_id = 'house'"));
  const LearnedObject* armchair = objects.FindByLabel("red armchair");
  EXPECT_TRUE(armchair != nullptr && armchair->id == 13);
  EXPECT_EQ((*house)->sites.Sessions("house")->size(), 2u);
  absl::StatusOr<std::vector<SiteRecord>> listed = (*directory)->List();
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 3u);
  EXPECT_EQ((*listed)[1].display_name, "Second floor");  // sorted: house, office-2, room

  // The catalogue remembers the import: the next start does not repeat it.
  absl::StatusOr<ImportReport> again = ImportSingleFile(source, **directory);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_TRUE(again->already_imported);
}

TEST(SingleFileImport, AnImportCutShortIsFinishedAndASiteMadeAfreshIsNotOverwritten) {
  testing::TempDir dir;
  const std::string source = CopyOfFixture(dir);
  {
    auto directory = SiteDirectory::Open(dir.File("cut"));
    ASSERT_TRUE(directory.ok());
    ASSERT_TRUE(ImportSingleFile(source, **directory).ok());
    // As if it had stopped after putting two sites in place: the third not there, the
    // import not recorded, a staged file left behind.
    ASSERT_TRUE((*directory)->Delete("room").ok());
    ASSERT_TRUE((*directory)->catalogue().WriteTransaction([&] {
      return (*directory)->catalogue().Execute("DELETE FROM imports");
    }).ok());
  }
  testing::WriteFileBytes(dir.File("cut/sites/room.semap.importing"), "half written");
  auto directory = SiteDirectory::Open(dir.File("cut"));
  ASSERT_TRUE(directory.ok());
  absl::StatusOr<ImportReport> finished = ImportSingleFile(source, **directory);
  ASSERT_TRUE(finished.ok()) << finished.status();
  EXPECT_THAT(finished->sites_already_there, UnorderedElementsAre("house", "office-2"));
  EXPECT_THAT(finished->sites_copied, UnorderedElementsAre("room"));
  EXPECT_EQ((*directory)->List()->size(), 3u);
  EXPECT_TRUE(ImportSingleFile(source, **directory)->already_imported);

  // A site made afresh under a name the import also has, with rows that differ only in
  // its record, is not overwritten, and nothing of the import is put in place.
  auto fresh = SiteDirectory::Open(dir.File("conflict"));
  ASSERT_TRUE(fresh.ok());
  ASSERT_TRUE((*fresh)->Create({"office-2", "a new floor", 0.05, 1.0}).ok());
  const absl::Status refused = ImportSingleFile(source, **fresh).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(refused.message()), HasSubstr("site 'office-2' is already in"));
  EXPECT_EQ((*(*fresh)->OpenSite("office-2"))->sites.Get("office-2")->display_name, "a new floor");
  EXPECT_EQ((*fresh)->List()->size(), 1u);
  EXPECT_FALSE(fs::exists(dir.File("conflict/sites/house.semap")));
  EXPECT_FALSE(fs::exists(dir.File("conflict/sites/house.semap.importing")));
}

TEST(SingleFileImport, ARowNoSiteClaimsFailsTheImportNamingItsTableAndImportsNothing) {
  testing::TempDir dir;
  const std::string source = CopyOfFixture(dir);
  {
    auto db = Database::OpenUnmigrated(source);
    ASSERT_TRUE(db.ok());
    // Written as a program without foreign keys could have: a session of no site.
    ASSERT_TRUE((*db)->Execute("PRAGMA foreign_keys = OFF").ok());
    ASSERT_TRUE((*db)->Execute("INSERT INTO sessions (site_id, session_id, robot_id, started_at, last_frame_at, "
                               "frames_accepted, frames_rejected, last_sequence, last_timestamp) "
                               "VALUES ('ghost', 's', 'r', 0, 0, 0, 0, 0, 0)").ok());
  }
  auto directory = SiteDirectory::Open(dir.File("data"));
  ASSERT_TRUE(directory.ok());
  for (int attempt = 0; attempt < 2; ++attempt) {
    const absl::Status refused = ImportSingleFile(source, **directory).status();
    EXPECT_EQ(refused.code(), absl::StatusCode::kDataLoss) << refused;
    EXPECT_THAT(std::string(refused.message()), HasSubstr("table sessions"));
    EXPECT_TRUE((*directory)->List()->empty()) << "a failed import put sites in place";
    EXPECT_EQ(Count((*directory)->catalogue(), "SELECT count(*) FROM imports"), 0);
    EXPECT_TRUE(fs::is_empty(dir.File("data/sites"))) << "staged files were left behind";
  }
}

TEST(SingleFileImport, AMissingFileIsNotFound) {
  testing::TempDir dir;
  auto directory = SiteDirectory::Open(dir.File("data"));
  ASSERT_TRUE(directory.ok());
  EXPECT_EQ(ImportSingleFile(dir.File("nothing.db"), **directory).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace semap::storage
