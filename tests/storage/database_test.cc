#include "storage/database.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "storage/migrations.h"
#include "tests/support/temp_dir.h"

namespace semap::storage {
namespace {

using ::testing::HasSubstr;

absl::StatusOr<std::string> QueryText(Database& db, const std::string& sql) {
  std::string text;
  absl::Status status = db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> s = db.Prepare(sql);
    if (!s.ok()) return s.status();
    absl::StatusOr<bool> row = s->Step();
    if (!row.ok()) return row.status();
    if (*row) text = s->ColumnText(0);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return text;
}

int64_t CountRows(Database& db, const std::string& table) {
  return std::stoll(*QueryText(db, "SELECT count(*) FROM " + table));
}

absl::Status InsertSite(Database& db, const std::string& id) {
  absl::StatusOr<Statement> insert =
      db.Prepare("INSERT INTO sites (site_id, resolution_m, created_at) VALUES (?, 0.05, 0)");
  if (!insert.ok()) return insert.status();
  return insert->Bind(1, id).Run();
}

TEST(Database, AnEmptyFileIsMigratedToTheLatestSchemaInWalModeWithForeignKeys) {
  testing::TempDir dir;
  absl::StatusOr<std::unique_ptr<Database>> db = Database::Open(dir.File("new.db"));
  ASSERT_TRUE(db.ok()) << db.status();
  EXPECT_EQ(*SchemaVersion(**db), LatestSchemaVersion());
  EXPECT_EQ(*QueryText(**db, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(*QueryText(**db, "PRAGMA foreign_keys"), "1");
  EXPECT_EQ(*QueryText(**db, "PRAGMA synchronous"), "2") << "FULL: each commit on the disk";
  for (const char* table : {"sites", "sessions", "map_tiles", "dictionaries", "words", "observations",
                            "similarity_edges", "clusters", "cluster_members", "learner_state", "objects",
                            "object_models", "object_places", "sightings", "object_state"}) {
    EXPECT_EQ(CountRows(**db, table), 0) << table;
  }
}

TEST(Database, CommitsNeedNotWaitForTheDiskWhenAsked) {
  testing::TempDir dir;
  Database::Options options;
  options.sync_every_commit = false;
  absl::StatusOr<std::unique_ptr<Database>> db = Database::Open(dir.File("normal.db"), options);
  ASSERT_TRUE(db.ok()) << db.status();
  EXPECT_EQ(*QueryText(**db, "PRAGMA synchronous"), "1") << "NORMAL: the WAL is synced at checkpoints";
}

TEST(Database, AMissingFileIsNotCreatedWhenCreatingIsOff) {
  testing::TempDir dir;
  Database::Options options;
  options.create_if_missing = false;
  EXPECT_FALSE(Database::Open(dir.File("absent.db"), options).ok());
  EXPECT_FALSE(std::filesystem::exists(dir.File("absent.db")));
}

TEST(Database, MigratesForwardStepByStep) {
  testing::TempDir dir;
  {
    absl::StatusOr<std::unique_ptr<Database>> db = Database::OpenUnmigrated(dir.File("old.db"));
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(Migrate(**db, 1).ok());
    EXPECT_EQ(*SchemaVersion(**db), 1);
    EXPECT_EQ(*QueryText(**db, "SELECT count(*) FROM sqlite_master WHERE name = 'sightings_by_object'"), "0");
    ASSERT_TRUE((*db)->WriteTransaction([&] { return InsertSite(**db, "kept"); }).ok());
    // Two sessions of a site stored before their roles were: the first defined the map.
    ASSERT_TRUE((*db)->WriteTransaction([&] {
      return (*db)->Execute(
          "INSERT INTO sessions (site_id, session_id, started_at, last_frame_at, last_timestamp) VALUES "
          "('kept', 'later', 20, 30, 0), ('kept', 'first', 10, 15, 0)");
    }).ok());
  }
  absl::StatusOr<std::unique_ptr<Database>> db = Database::Open(dir.File("old.db"));
  ASSERT_TRUE(db.ok()) << db.status();
  EXPECT_EQ(*SchemaVersion(**db), LatestSchemaVersion());
  EXPECT_EQ(*QueryText(**db, "SELECT count(*) FROM sqlite_master WHERE name = 'sightings_by_object'"), "1");
  EXPECT_EQ(*QueryText(**db, "SELECT count(*) FROM sqlite_master WHERE name = 'objects_by_label'"), "1");
  EXPECT_EQ(*QueryText(**db, "SELECT count(*) FROM sqlite_master WHERE name = 'learner_state'"), "1");
  EXPECT_EQ(*QueryText(**db, "SELECT site_id FROM sites"), "kept");
  EXPECT_EQ(*QueryText(**db, "SELECT session_id FROM sessions WHERE defines_map_frame = 1"), "first");
  EXPECT_EQ(*QueryText(**db, "SELECT count(*) FROM sessions WHERE defines_map_frame = 1"), "1");
}

TEST(Database, ReopeningKeepsCommittedData) {
  testing::TempDir dir;
  {
    auto db = Database::Open(dir.File("a"));
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->WriteTransaction([&] { return InsertSite(**db, "lab"); }).ok());
  }
  auto db = Database::Open(dir.File("a"));
  ASSERT_TRUE(db.ok());
  EXPECT_EQ(*QueryText(**db, "SELECT site_id FROM sites"), "lab");
}

TEST(Database, AFailingTransactionBodyRollsBackEverything) {
  auto db = Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  const absl::Status status = (*db)->WriteTransaction([&]() -> absl::Status {
    if (absl::Status s = InsertSite(**db, "first"); !s.ok()) return s;
    return absl::InternalError("the second half failed");
  });
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_EQ(CountRows(**db, "sites"), 0);
}

TEST(Database, AStatementFailingMidTransactionRollsBackTheEarlierWrites) {
  auto db = Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  // A trigger that refuses one particular row stands in for a disk or constraint error.
  ASSERT_TRUE((*db)->WriteTransaction([&] {
    return (*db)->Execute(
        "CREATE TRIGGER refuse BEFORE INSERT ON sites WHEN NEW.site_id = 'bad' "
        "BEGIN SELECT RAISE(ABORT, 'refused on purpose'); END");
  }).ok());
  const absl::Status status = (*db)->WriteTransaction([&]() -> absl::Status {
    for (const char* id : {"a", "b", "bad", "c"}) {
      if (absl::Status s = InsertSite(**db, id); !s.ok()) return s;
    }
    return absl::OkStatus();
  });
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(std::string(status.message()), HasSubstr("refused on purpose"));
  EXPECT_EQ(CountRows(**db, "sites"), 0);
  // The connection is usable afterwards.
  EXPECT_TRUE((*db)->WriteTransaction([&] { return InsertSite(**db, "a"); }).ok());
  EXPECT_EQ(CountRows(**db, "sites"), 1);
}

TEST(Database, AnInjectedWriteFaultFailsTheNthWriteAndRollsBackItsTransaction) {
  auto db = Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  auto insert_three = [&]() {
    return (*db)->WriteTransaction([&]() -> absl::Status {
      for (const char* id : {"a", "b", "c"}) {
        if (absl::Status s = InsertSite(**db, id); !s.ok()) return s;
      }
      return absl::OkStatus();
    });
  };
  // Three inserts and the COMMIT: four writes, each of which can fail.
  for (int n = 1; n <= 4; ++n) {
    (*db)->write_faults().Arm(n, absl::ResourceExhaustedError("disk full (injected)"));
    const absl::Status status = insert_three();
    EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted) << "write " << n;
    EXPECT_EQ(CountRows(**db, "sites"), 0) << "write " << n;
  }
  (*db)->write_faults().Arm(5, absl::ResourceExhaustedError("disk full (injected)"));
  EXPECT_TRUE(insert_three().ok());
  EXPECT_EQ((*db)->write_faults().writes(), 4);
  EXPECT_EQ(CountRows(**db, "sites"), 3);
  // One failure only, then writes go through again; reads are never failed.
  (*db)->write_faults().Arm(1, absl::UnavailableError("I/O error (injected)"), /*only_one=*/true);
  EXPECT_FALSE((*db)->WriteTransaction([&] { return InsertSite(**db, "d"); }).ok());
  EXPECT_EQ(CountRows(**db, "sites"), 3);
  EXPECT_TRUE((*db)->WriteTransaction([&] { return InsertSite(**db, "d"); }).ok());
  EXPECT_EQ(CountRows(**db, "sites"), 4);
  (*db)->write_faults().Disarm();
}

TEST(Database, NestedTransactionsJoinTheOuterOne) {
  auto db = Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  const absl::Status status = (*db)->WriteTransaction([&]() -> absl::Status {
    if (absl::Status s = (*db)->WriteTransaction([&] { return InsertSite(**db, "inner"); }); !s.ok()) return s;
    return absl::AbortedError("outer gives up");
  });
  EXPECT_EQ(status.code(), absl::StatusCode::kAborted);
  EXPECT_EQ(CountRows(**db, "sites"), 0);
}

TEST(Database, AFileThatIsNotADatabaseIsReportedByName) {
  testing::TempDir dir;
  const std::string path = dir.File("garbage.db");
  testing::WriteFileBytes(path, std::string(4096, '\x5a') + "this is not sqlite");
  absl::StatusOr<std::unique_ptr<Database>> db = Database::Open(path);
  ASSERT_FALSE(db.ok());
  EXPECT_EQ(db.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(std::string(db.status().message()), HasSubstr(path));
  EXPECT_THAT(std::string(db.status().message()), HasSubstr("not a database"));
  EXPECT_EQ(testing::ReadFileBytes(path).substr(4096), "this is not sqlite");  // left as it was
}

TEST(Database, AFileWithANewerSchemaIsRefused) {
  testing::TempDir dir;
  {
    auto db = Database::Open(dir.File("future.db"));
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->WriteTransaction([&] {
      return (*db)->Execute("INSERT INTO schema_version VALUES (99, 'from the future', 0)");
    }).ok());
  }
  auto db = Database::Open(dir.File("future.db"));
  ASSERT_FALSE(db.ok());
  EXPECT_EQ(db.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(db.status().message()), HasSubstr("schema version 99"));
}

}  // namespace
}  // namespace semap::storage
