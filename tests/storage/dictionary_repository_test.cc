// Dictionaries through SQLite: restored word for word, across a reopen, appended to.

#include "storage/dictionary_repository.h"

#include <random>

#include <gtest/gtest.h>

#include "core/description/laser_descriptors.h"
#include "storage/site_repository.h"
#include "tests/support/temp_dir.h"

namespace semap::storage {
namespace {

std::vector<float> RandomHistogram(std::mt19937_64& rng, std::size_t bins) {
  std::gamma_distribution<float> gamma(0.4f, 1.0f);
  std::vector<float> h(bins);
  float sum = 0;
  for (float& v : h) sum += v = gamma(rng);
  for (float& v : h) v /= sum;
  return h;
}

TEST(DictionaryRepository, RoundTripsWordsExactlyAcrossAReopenAndAppends) {
  ::semap::testing::TempDir dir;
  const std::string path = dir.File("data");
  std::mt19937_64 rng(11);
  OnlineDictionary tld({DescriptorType::kTld, 0.3}), size({DescriptorType::kSize, 0.01});
  std::vector<std::vector<float>> queries;
  {
    auto db = Database::Open(path);
    ASSERT_TRUE(db.ok()) << db.status();
    ASSERT_TRUE(SiteRepository(**db).Create({"lab", "", 0.05, 0}).ok());
    for (int i = 0; i < 200; ++i) {
      queries.push_back(RandomHistogram(rng, 180));
      tld.Learn(queries.back());
      size.Learn({static_cast<float>(i % 37) * 0.05f});
    }
    DictionaryRepository repo(**db);
    ASSERT_TRUE(repo.Save("lab", tld).ok());
    ASSERT_TRUE(repo.Save("lab", tld).ok());  // again before marking: harmless
    tld.MarkStored();
    ASSERT_TRUE(repo.Save("lab", size).ok());
  }
  ASSERT_GT(tld.size(), 20u);
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok()) << db.status();
  DictionaryRepository repo(**db);
  absl::StatusOr<std::vector<OnlineDictionary>> loaded = repo.Load("lab");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_EQ(loaded->size(), 2u);
  const OnlineDictionary& size_back = (*loaded)[0];  // ordered by type name: size, tld
  OnlineDictionary& tld_back = (*loaded)[1];
  ASSERT_EQ(tld_back.options().type, DescriptorType::kTld);
  EXPECT_EQ(tld_back.options().threshold, 0.3);
  ASSERT_EQ(tld_back.size(), tld.size());
  ASSERT_EQ(size_back.size(), size.size());
  for (std::size_t w = 0; w < tld.size(); ++w) EXPECT_EQ(tld_back.word(static_cast<int32_t>(w)), tld.word(static_cast<int32_t>(w)));
  // The restored dictionary answers every earlier query as the original does.
  for (const auto& q : queries) EXPECT_EQ(tld_back.Find(q), tld.Find(q));
  // New words append: a second save writes only them.
  const std::size_t before = tld_back.size();
  std::vector<float> spike(180, 0.0f);
  spike[0] = 1.0f;
  const int32_t added = tld_back.Learn(spike);
  ASSERT_TRUE(repo.Save("lab", tld_back).ok());
  absl::StatusOr<std::vector<OnlineDictionary>> again = repo.Load("lab");
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_GE((*again)[1].size(), before);
  EXPECT_EQ((*again)[1].size(), tld_back.size());
  EXPECT_EQ((*again)[1].word(added), spike);
}

TEST(DictionaryRepository, RefusesAnotherThresholdAndReportsCorruptWords) {
  auto db = Database::OpenInMemory();
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(SiteRepository(**db).Create({"lab", "", 0.05, 0}).ok());
  DictionaryRepository repo(**db);
  OnlineDictionary a({DescriptorType::kTld, 0.1});
  a.Learn({0.5f, 0.5f});
  ASSERT_TRUE(repo.Save("lab", a).ok());
  OnlineDictionary b({DescriptorType::kTld, 0.2});
  EXPECT_EQ(repo.Save("lab", b).code(), absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE((*db)->WriteTransaction([&] { return (*db)->Execute("UPDATE words SET descriptor = x'0102030405'"); }).ok());
  absl::StatusOr<std::vector<OnlineDictionary>> loaded = repo.Load("lab");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(loaded.status().message().find("tld"), std::string::npos) << loaded.status();
}

}  // namespace
}  // namespace semap::storage
