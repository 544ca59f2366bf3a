// What a robot keeps to resend after a reconnect (robot-agent/kept_frames.h).

#include "robot-agent/kept_frames.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace semap::agent {
namespace {

v1::SensorFrame Frame(uint64_t sequence, std::size_t ranges = 100) {
  v1::SensorFrame frame;
  frame.set_sequence(sequence);
  for (std::size_t i = 0; i < ranges; ++i) frame.mutable_scan()->add_ranges(1.0f);
  return frame;
}

v1::FrameAccepted Accepted(uint64_t durable, uint64_t replay_from) {
  v1::FrameAccepted accepted;
  accepted.set_durable_sequence(durable);
  accepted.set_replay_from(replay_from);
  return accepted;
}

std::vector<uint64_t> Sequences(const std::deque<v1::SensorFrame>& frames) {
  std::vector<uint64_t> sequences;
  for (const v1::SensorFrame& f : frames) sequences.push_back(f.sequence());
  return sequences;
}

TEST(KeptFrames, KeepsFromTheOldestOpenTracksFirstFrameNotOnlyAfterWhatIsStored) {
  KeptFrames kept(1 << 20);
  for (uint64_t s = 1; s <= 10; ++s) kept.Add(Frame(s));
  kept.Acknowledged(Accepted(8, 5));  // stored to 8, a track open since 5
  EXPECT_EQ(kept.last_durable(), 8u);
  EXPECT_EQ(Sequences(kept.TakeFrom(5)), (std::vector<uint64_t>{5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(kept.size(), 0u);
  EXPECT_EQ(kept.bytes(), 0u);
}

TEST(KeptFrames, AServerThatDoesNotReplayHasOnlyTheUnstoredFramesKept) {
  KeptFrames kept(1 << 20);
  for (uint64_t s = 1; s <= 6; ++s) kept.Add(Frame(s));
  kept.Acknowledged(Accepted(4, 0));
  EXPECT_EQ(ResumeFrom(4, 0), 5u);
  EXPECT_EQ(Sequences(kept.TakeFrom(ResumeFrom(4, 0))), (std::vector<uint64_t>{5, 6}));
}

TEST(KeptFrames, StoredFramesBeyondTheBudgetGoOldestFirstButUnstoredOnesStay) {
  const std::size_t frame_bytes = Frame(1).ByteSizeLong();
  KeptFrames kept(3 * frame_bytes);  // room for three
  for (uint64_t s = 1; s <= 8; ++s) kept.Add(Frame(s));
  EXPECT_EQ(kept.bytes(), 8 * frame_bytes);
  // Stored to 4, a track open since 1: frames 1-4 may be replayed, but only three fit
  // beside the four unstored; the stored ones go, the unstored never do.
  kept.Acknowledged(Accepted(4, 1));
  EXPECT_EQ(kept.size(), 4u);
  EXPECT_EQ(kept.bytes(), 4 * frame_bytes);
  EXPECT_EQ(Sequences(kept.TakeFrom(1)), (std::vector<uint64_t>{5, 6, 7, 8}));
  // Within the budget, what may be replayed is kept.
  for (uint64_t s = 9; s <= 11; ++s) kept.Add(Frame(s));
  kept.Acknowledged(Accepted(11, 9));
  EXPECT_EQ(Sequences(kept.TakeFrom(9)), (std::vector<uint64_t>{9, 10, 11}));
}

}  // namespace
}  // namespace semap::agent
