// Which sessions a site forgets: the old, then the least recently fed beyond the count,
// never one with tracks open.

#include "core/pipeline/session_pruning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace semap {
namespace {

using ::testing::UnorderedElementsAre;

std::map<std::string, SessionRecord> Fed(const std::map<std::string, double>& last_frame_at) {
  std::map<std::string, SessionRecord> sessions;
  for (const auto& [id, at] : last_frame_at) {
    sessions[id].session_id = id;
    sessions[id].last_frame_at = at;
  }
  return sessions;
}

constexpr double kDay = 24 * 3600.0;

TEST(SessionPruning, SessionsLastFedLongerAgoThanTheAgeAreForgotten) {
  SessionPruneOptions options;
  options.max_age_s = 30 * kDay;
  const double now = 100 * kDay;
  const auto sessions = Fed({{"old", now - 31 * kDay}, {"recent", now - 29 * kDay}, {"today", now}});
  EXPECT_THAT(SessionsToForget(sessions, {}, options, now), UnorderedElementsAre("old"));
}

TEST(SessionPruning, BeyondTheCountTheLeastRecentlyFedGoFirstAndLiveOnesStay) {
  SessionPruneOptions options;
  options.max_count = 2;
  const auto sessions = Fed({{"a", 10.0}, {"b", 20.0}, {"c", 30.0}, {"d", 40.0}});
  EXPECT_THAT(SessionsToForget(sessions, {}, options, 50.0), UnorderedElementsAre("a", "b"));
  // "a" has tracks open: it stays and counts, so two of the others go.
  EXPECT_THAT(SessionsToForget(sessions, {"a"}, options, 50.0), UnorderedElementsAre("b", "c"));
  // An old session with tracks open stays too.
  options.max_age_s = 15.0;
  EXPECT_THAT(SessionsToForget(sessions, {"a"}, options, 50.0), UnorderedElementsAre("b", "c"));
}

TEST(SessionPruning, WithinTheCountAndAgeNothingIsForgotten) {
  const auto sessions = Fed({{"a", 10.0}, {"b", 20.0}});
  EXPECT_TRUE(SessionsToForget(sessions, {}, SessionPruneOptions{}, 30.0).empty());
}

}  // namespace
}  // namespace semap
