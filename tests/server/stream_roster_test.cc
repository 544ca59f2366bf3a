// The roster of long calls: at most `max` at once, a call silent for idle_s ended, and the
// one silent longest giving its place to a newcomer once it has been silent yield_after_s.

#include "server/stream_roster.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace semap::server {
namespace {

using ::testing::HasSubstr;

// A call whose silence the test sets, recording how it was ended.
class FakeCall final : public LongCall {
 public:
  explicit FakeCall(double waiting_since) : waiting_since_(waiting_since) {}
  double WaitingOnPeerSince() const override { return waiting_since_; }
  void End(const grpc::Status& why, bool for_silence) override {
    ended = why;
    ended_for_silence = for_silence;
  }
  double waiting_since_;
  std::optional<grpc::Status> ended;
  bool ended_for_silence = false;
};

StreamRoster::Options Roster(std::size_t max) {
  StreamRoster::Options options;
  options.max = max;
  options.idle_s = 30.0;
  options.yield_after_s = 5.0;
  return options;
}

TEST(StreamRoster, BeyondMaxANewcomerIsRefusedWhileNoMemberHasBeenSilentLongEnough) {
  StreamRoster roster(Roster(2));
  auto busy = std::make_shared<FakeCall>(LongCall::kNotWaiting);  // the server owes it a step
  auto quiet = std::make_shared<FakeCall>(98.0);                 // silent 2 s at t=100
  ASSERT_TRUE(roster.Join(busy, 100.0).ok());
  ASSERT_TRUE(roster.Join(quiet, 100.0).ok());
  const grpc::Status refused = roster.Join(std::make_shared<FakeCall>(LongCall::kNotWaiting), 100.0);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(), HasSubstr("at most 2 streams at once (--max-streams)"));
  EXPECT_FALSE(busy->ended || quiet->ended);
}

TEST(StreamRoster, TheMemberSilentLongestYieldsItsPlaceOnceSilentLongEnough) {
  StreamRoster roster(Roster(2));
  auto a = std::make_shared<FakeCall>(90.0), b = std::make_shared<FakeCall>(80.0);
  ASSERT_TRUE(roster.Join(a, 100.0).ok());
  ASSERT_TRUE(roster.Join(b, 100.0).ok());
  auto newcomer = std::make_shared<FakeCall>(LongCall::kNotWaiting);
  ASSERT_TRUE(roster.Join(newcomer, 100.0).ok());
  ASSERT_TRUE(b->ended.has_value());  // silent 20 s, a only 10
  EXPECT_EQ(b->ended->error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(b->ended->error_message(), HasSubstr("silent for 20 s"));
  EXPECT_TRUE(b->ended_for_silence);
  EXPECT_FALSE(a->ended.has_value());
  EXPECT_EQ(roster.size(), 2u);
  roster.Leave(b.get());  // the ended call's own leaving changes nothing
  EXPECT_EQ(roster.size(), 2u);
}

TEST(StreamRoster, MembersSilentForTheIdleTimeAreEndedAndLeave) {
  StreamRoster roster(Roster(4));
  auto idle = std::make_shared<FakeCall>(60.0), recent = std::make_shared<FakeCall>(95.0);
  auto owed = std::make_shared<FakeCall>(LongCall::kNotWaiting);
  for (const auto& call : {idle, recent, owed}) ASSERT_TRUE(roster.Join(call, 100.0).ok());
  roster.EndIdle(100.0);
  ASSERT_TRUE(idle->ended.has_value());
  EXPECT_THAT(idle->ended->error_message(), HasSubstr("silent for 40 s (--stream-idle-s 30)"));
  EXPECT_FALSE(recent->ended || owed->ended);
  EXPECT_EQ(roster.size(), 2u);
}

TEST(StreamRoster, EndAllEndsEveryMemberWithTheReasonGiven) {
  StreamRoster roster(Roster(4));
  auto a = std::make_shared<FakeCall>(LongCall::kNotWaiting), b = std::make_shared<FakeCall>(99.0);
  ASSERT_TRUE(roster.Join(a, 100.0).ok());
  ASSERT_TRUE(roster.Join(b, 100.0).ok());
  roster.EndAll(grpc::Status(grpc::StatusCode::UNAVAILABLE, "shutting down"));
  for (const auto& call : {a, b}) {
    ASSERT_TRUE(call->ended.has_value());
    EXPECT_EQ(call->ended->error_message(), "shutting down");
    EXPECT_FALSE(call->ended_for_silence);
  }
  EXPECT_EQ(roster.size(), 0u);
}

}  // namespace
}  // namespace semap::server
