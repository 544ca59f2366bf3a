#include "storage/site_directory.h"

#include <atomic>
#include <filesystem>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"

#include "tests/support/temp_dir.h"

namespace semap::storage {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

SiteRecord Record(const std::string& id, const std::string& name = "") { return {id, name, 0.05, 1.0}; }

std::vector<std::string> Ids(const std::vector<SiteRecord>& records) {
  std::vector<std::string> ids;
  for (const SiteRecord& r : records) ids.push_back(r.site_id);
  return ids;
}

SessionRecord Session(const std::string& id) {
  SessionRecord session;
  session.session_id = id;
  session.robot_id = "robot";
  return session;
}

TEST(SiteDirectory, EachSiteIsAFileOfItsOwnHoldingItsRecordAndNothingElse) {
  testing::TempDir dir;
  auto directory = SiteDirectory::Open(dir.File("data"));
  ASSERT_TRUE(directory.ok()) << directory.status();
  ASSERT_TRUE((*directory)->Create(Record("lab", "the lab")).ok());
  ASSERT_TRUE((*directory)->Create(Record("hall")).ok());
  EXPECT_EQ((*directory)->Create(Record("lab")).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ((*directory)->Create(Record("a/b")).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Ids(*(*directory)->List()), (std::vector<std::string>{"hall", "lab"}));
  EXPECT_TRUE(fs::exists(dir.File("data/sites/lab.semap")));
  EXPECT_TRUE(fs::exists(dir.File("data/catalogue.semap")));

  auto lab = (*directory)->OpenSite("lab");
  ASSERT_TRUE(lab.ok()) << lab.status();
  EXPECT_EQ(Ids(*(*lab)->sites.List()), (std::vector<std::string>{"lab"}));
  EXPECT_EQ((*lab)->sites.Get("lab")->display_name, "the lab");
  ASSERT_TRUE((*lab)->sites.SaveSessions("lab", {Session("tour")}).ok());
  lab->reset();

  ASSERT_TRUE((*directory)->Delete("lab").ok());
  EXPECT_FALSE(fs::exists(dir.File("data/sites/lab.semap")));
  EXPECT_EQ(Ids(*(*directory)->List()), (std::vector<std::string>{"hall"}));
  EXPECT_EQ((*directory)->Delete("lab").code(), absl::StatusCode::kNotFound);
  EXPECT_EQ((*directory)->OpenSite("lab").status().code(), absl::StatusCode::kNotFound);
  // Created again, it starts empty: nothing of the deleted one is left anywhere.
  ASSERT_TRUE((*directory)->Create(Record("lab")).ok());
  EXPECT_TRUE((*(*directory)->OpenSite("lab"))->sites.Sessions("lab")->empty());
}

TEST(SiteDirectory, AMissingOrDamagedFileFailsOnlyItsOwnSiteNamingTheFile) {
  testing::TempDir dir;
  auto directory = SiteDirectory::Open(dir.path());
  ASSERT_TRUE(directory.ok()) << directory.status();
  for (const std::string id : {"gone", "broken", "fine"}) ASSERT_TRUE((*directory)->Create(Record(id)).ok());
  fs::remove((*directory)->SiteFilePath("gone"));
  const std::string broken = (*directory)->SiteFilePath("broken");
  const std::string garbage = std::string("SQLite format 3") + std::string(4096, '\x13');
  testing::WriteFileBytes(broken, garbage);

  const absl::Status gone = (*directory)->OpenSite("gone").status();
  EXPECT_EQ(gone.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(std::string(gone.message()), HasSubstr((*directory)->SiteFilePath("gone") + " is missing"));
  const absl::Status damaged = (*directory)->OpenSite("broken").status();
  EXPECT_EQ(damaged.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(std::string(damaged.message()), HasSubstr(broken));
  EXPECT_EQ(testing::ReadFileBytes(broken), garbage);
  EXPECT_TRUE((*directory)->OpenSite("fine").ok());
  EXPECT_EQ((*directory)->List()->size(), 3u) << "damaged sites stay listed, to be repaired or deleted";
  // Reopened, the directory opens all the same.
  directory->reset();
  EXPECT_TRUE(SiteDirectory::Open(dir.path()).ok());
}

TEST(SiteDirectory, ABackupIsASiteFileThatAnotherDirectoryAdoptsAndAMisnamedFileIsLeft) {
  testing::TempDir dir;
  auto first = SiteDirectory::Open(dir.File("first"));
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_TRUE((*first)->Create(Record("house", "the house")).ok());
  ASSERT_TRUE((*(*first)->OpenSite("house"))->sites.SaveSessions("house", {Session("day1"), Session("day2")}).ok());
  fs::create_directories(dir.File("second/sites"));
  ASSERT_TRUE((*first)->Backup("house", dir.File("second/sites/house.semap")).ok());
  ASSERT_TRUE((*first)->Backup("house", dir.File("second/sites/elsewhere.semap")).ok());
  EXPECT_EQ((*first)->Backup("nowhere", dir.File("x.semap")).code(), absl::StatusCode::kNotFound);

  auto second = SiteDirectory::Open(dir.File("second"));
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ(Ids(*(*second)->List()), (std::vector<std::string>{"house"}))
      << "a file named for another site than it holds is not listed";
  EXPECT_TRUE(fs::exists(dir.File("second/sites/elsewhere.semap"))) << "...and left where it is";
  auto house = (*second)->OpenSite("house");
  ASSERT_TRUE(house.ok()) << house.status();
  EXPECT_EQ((*house)->sites.Get("house")->display_name, "the house");
  EXPECT_EQ((*house)->sites.Sessions("house")->size(), 2u);
}

TEST(SiteDirectory, ACrashBetweenTheStepsOfCreatingOrDeletingLeavesAWholeSiteOrNone) {
  testing::TempDir dir;
  {
    auto directory = SiteDirectory::Open(dir.path());
    ASSERT_TRUE(directory.ok()) << directory.status();
    ASSERT_TRUE((*directory)->Create(Record("deleting")).ok());
    ASSERT_TRUE((*directory)->Create(Record("kept")).ok());
  }
  // Delete renamed the file away and stopped before unlisting it; Create wrote a file
  // aside and stopped before putting it in place.
  fs::rename(dir.File("sites/deleting.semap"), dir.File("sites/deleting.semap.deleted"));
  testing::WriteFileBytes(dir.File("sites/half.semap.creating"), "partial");
  testing::WriteFileBytes(dir.File("sites/moved.semap.importing"), "partial");
  // A deletion of "kept" that stopped after renaming, before "kept" was created anew: the
  // stale file must not unlist the site that has a file again.
  fs::copy_file(dir.File("sites/kept.semap"), dir.File("sites/kept.semap.deleted"));
  {
    auto directory = SiteDirectory::Open(dir.path());
    ASSERT_TRUE(directory.ok()) << directory.status();
    EXPECT_EQ(Ids(*(*directory)->List()), (std::vector<std::string>{"kept"}));
    EXPECT_TRUE((*directory)->OpenSite("kept").ok());
    for (const std::string leftover : {"deleting.semap.deleted", "half.semap.creating", "moved.semap.importing",
                                       "kept.semap.deleted"}) {
      EXPECT_FALSE(fs::exists(dir.File("sites/" + leftover))) << leftover;
    }
    // A write-ahead log left by a file moved away after a crash is not replayed onto a new
    // site of that id.
    testing::WriteFileBytes(dir.File("sites/half.semap-wal"), std::string(4096, '\x01'));
    ASSERT_TRUE((*directory)->Create(Record("half", "new")).ok());
    EXPECT_FALSE(fs::exists(dir.File("sites/half.semap-wal")));
  }
  auto reopened = SiteDirectory::Open(dir.path());
  ASSERT_TRUE(reopened.ok()) << reopened.status();
  EXPECT_EQ((*(*reopened)->OpenSite("half"))->sites.Get("half")->display_name, "new");
}

TEST(SiteDirectory, OneServerADirectoryAndAReaderBesideIt) {
  testing::TempDir dir;
  auto owner = SiteDirectory::Open(dir.path());
  ASSERT_TRUE(owner.ok()) << owner.status();
  ASSERT_TRUE((*owner)->Create(Record("lab")).ok());
  const absl::Status second = SiteDirectory::Open(dir.path()).status();
  EXPECT_EQ(second.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(second.message()), HasSubstr("in use by another semap-server"));
  // A reader (semap-admin) opens beside it, changes nothing and can back up.
  SiteDirectory::Options reading;
  reading.read_only = true;
  testing::WriteFileBytes(dir.File("sites/stray.semap.creating"), "a server's file being written");
  auto reader = SiteDirectory::Open(dir.path(), reading);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_TRUE(fs::exists(dir.File("sites/stray.semap.creating"))) << "a reader recovers nothing";
  EXPECT_EQ(Ids(*(*reader)->List()), (std::vector<std::string>{"lab"}));
  EXPECT_EQ((*reader)->Create(Record("hall")).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ((*reader)->Delete("lab").code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE((*reader)->Backup("lab", dir.File("lab-copy.semap")).ok());
  EXPECT_EQ(SiteDirectory::Open(dir.File("nowhere"), reading).status().code(), absl::StatusCode::kNotFound);
}

// Each write of the writer adds ten sessions in one transaction; every backup, taken
// while it writes, holds a whole number of those transactions.
TEST(SiteDirectory, ABackupTakenWhileTheSiteIsWrittenIsOneConsistentSnapshot) {
  testing::TempDir dir;
  auto directory = SiteDirectory::Open(dir.path());
  ASSERT_TRUE(directory.ok()) << directory.status();
  ASSERT_TRUE((*directory)->Create(Record("busy")).ok());
  auto file = (*directory)->OpenSite("busy");
  ASSERT_TRUE(file.ok());
  constexpr int kPerTransaction = 10;
  std::atomic<int> batches{0};
  std::atomic<bool> done{false}, writer_finished{false};
  absl::Status written;
  std::jthread writer([&] {
    for (int batch = 0; !done && batch < 100000 && written.ok(); ++batch) {
      std::vector<SessionRecord> sessions;
      for (int k = 0; k < kPerTransaction; ++k) sessions.push_back(Session(absl::StrCat(batch, "-", k)));
      written = (*file)->sites.SaveSessions("busy", sessions);
      if (written.ok()) ++batches;
    }
    writer_finished = true;
  });
  // Stops the writer however the test returns.
  struct StopWriter {
    std::atomic<bool>& done;
    ~StopWriter() { done = true; }
  } stop{done};
  while (batches < 5 && !writer_finished) std::this_thread::yield();  // the writer is under way
  ASSERT_GE(batches.load(), 5) << written;
  std::vector<std::size_t> counts;
  for (int copy = 0; copy < 8; ++copy) {
    const std::string path = dir.File(absl::StrCat("backup-", copy, ".semap"));
    ASSERT_TRUE((*directory)->Backup("busy", path).ok());
    auto copied = Database::Open(path);
    ASSERT_TRUE(copied.ok()) << copied.status();
    absl::StatusOr<std::vector<SessionRecord>> sessions = SiteRepository(**copied).Sessions("busy");
    ASSERT_TRUE(sessions.ok()) << sessions.status();
    counts.push_back(sessions->size());
  }
  done = true;
  writer.join();
  ASSERT_TRUE(written.ok()) << written;
  const std::size_t final_count = static_cast<std::size_t>(batches.load()) * kPerTransaction;
  for (std::size_t count : counts) EXPECT_EQ(count % kPerTransaction, 0u) << "a backup held part of a transaction";
  EXPECT_GT(counts.front(), 0u);
  EXPECT_LT(counts.front(), final_count) << "the backups were not taken while the site was written";
}

TEST(SiteDirectory, TheDirectorysWriteFaultsFailEveryFileOfIt) {
  testing::TempDir dir;
  auto directory = SiteDirectory::Open(dir.path());
  ASSERT_TRUE(directory.ok()) << directory.status();
  ASSERT_TRUE((*directory)->Create(Record("lab")).ok());
  auto lab = (*directory)->OpenSite("lab");
  ASSERT_TRUE(lab.ok());
  (*directory)->write_faults().Arm(1, absl::ResourceExhaustedError("disk full (injected)"));
  EXPECT_EQ((*lab)->sites.SaveSessions("lab", {Session("tour")}).code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ((*directory)->Create(Record("hall")).code(), absl::StatusCode::kResourceExhausted);
  (*directory)->write_faults().Disarm();
  EXPECT_TRUE((*directory)->Create(Record("hall")).ok());
}

TEST(SiteDirectory, AFileWhereTheDirectoryShouldBeIsRefusedWithAHint) {
  testing::TempDir dir;
  testing::WriteFileBytes(dir.File("semap.db"), "");
  const absl::Status refused = SiteDirectory::Open(dir.File("semap.db")).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(refused.message()), HasSubstr("--db"));
}

}  // namespace
}  // namespace semap::storage
