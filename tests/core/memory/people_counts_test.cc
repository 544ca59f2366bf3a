// People are counted, not kept as objects (issue 27, item 5): sightings per square of the
// map and hour, bounded by age.

#include "core/memory/people_counts.h"

#include <gtest/gtest.h>

namespace semap {
namespace {

constexpr double kHour = 3600.0;
constexpr double kDay = 24 * kHour;
const double kNoon = 20000 * kDay + 12 * kHour;  // a day of 2024, noon UTC

TEST(PeopleCounts, CountsEachSightingInItsSquareAndHour) {
  PeopleCounts people(PeopleCountOptions{});
  people.Add({1.0, 1.0}, kNoon);
  people.Add({3.9, 0.2}, kNoon + 600);       // the same 4 m square, the same hour
  people.Add({4.1, 1.0}, kNoon + 700);       // the square east of it
  people.Add({-0.1, 1.0}, kNoon + 800);      // west of the origin: a square of its own
  people.Add({1.0, 1.0}, kNoon + kHour);     // the next hour
  const std::vector<PeopleCount> counts = people.Between(kNoon - kDay, kNoon + kDay, 100);
  ASSERT_EQ(counts.size(), 4u);
  const int64_t hour = static_cast<int64_t>(kNoon / kHour);
  EXPECT_EQ(counts[0].Key(), std::tuple(hour, -1, 0));
  EXPECT_EQ(counts[0].sightings, 1);
  EXPECT_EQ(counts[1].Key(), std::tuple(hour, 0, 0));
  EXPECT_EQ(counts[1].sightings, 2);
  EXPECT_EQ(counts[2].Key(), std::tuple(hour, 1, 0));
  EXPECT_EQ(counts[3].Key(), std::tuple(hour + 1, 0, 0));
}

TEST(PeopleCounts, GivesTheHoursThatOverlapTheIntervalOldestFirstAtMostMax) {
  PeopleCounts people(PeopleCountOptions{});
  for (int h = 0; h < 10; ++h) people.Add({1.0, 1.0}, kNoon + h * kHour);
  // From half past the third hour to the sixth's start: the third, fourth and fifth.
  const std::vector<PeopleCount> some = people.Between(kNoon + 2.5 * kHour, kNoon + 5 * kHour, 100);
  ASSERT_EQ(some.size(), 3u);
  EXPECT_EQ(some.front().hour, static_cast<int64_t>(kNoon / kHour) + 2);
  EXPECT_EQ(people.Between(kNoon, kNoon + kDay, 4).size(), 4u);
  EXPECT_TRUE(people.Between(kNoon + kDay, kNoon + 2 * kDay, 100).empty());
}

TEST(PeopleCounts, DropsHoursOlderThanItKeepsAndSaysWhichForStorage) {
  PeopleCountOptions options;
  options.keep_s = 2 * kDay;
  PeopleCounts people(options);
  people.Add({1.0, 1.0}, kNoon);
  people.Add({1.0, 1.0}, kNoon + kDay);
  EXPECT_EQ(people.size(), 2u);
  EXPECT_EQ(people.Changed().size(), 2u);
  people.ClearDirty();
  people.Add({9.0, 1.0}, kNoon + 2.5 * kDay);  // the first is now older than two days
  EXPECT_EQ(people.size(), 2u);
  ASSERT_EQ(people.dropped().size(), 1u);
  EXPECT_EQ(std::get<0>(*people.dropped().begin()), static_cast<int64_t>(kNoon / kHour));
  ASSERT_EQ(people.Changed().size(), 1u);
  EXPECT_EQ(people.Changed().front().cell_x, 2);
}

TEST(PeopleCounts, RestoredCountsGoOnCounting) {
  PeopleCounts people(PeopleCountOptions{});
  const int64_t hour = static_cast<int64_t>(kNoon / kHour);
  people.Restore({hour, 0, 0, 7});
  EXPECT_TRUE(people.Changed().empty());
  people.Add({1.0, 1.0}, kNoon + 60);
  ASSERT_EQ(people.Changed().size(), 1u);
  EXPECT_EQ(people.Changed().front().sightings, 8);
}

}  // namespace
}  // namespace semap
