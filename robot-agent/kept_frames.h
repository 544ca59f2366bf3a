#ifndef SEMAP_ROBOT_AGENT_KEPT_FRAMES_H_
#define SEMAP_ROBOT_AGENT_KEPT_FRAMES_H_

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>

#include "semap/v1/ingest.pb.h"

namespace semap::agent {

// The first frame of a session to send again after a reconnect: the first of the oldest
// track open at the last stored frame, or the frame after it from a server that does not
// replay (replay_from 0).
uint64_t ResumeFrom(uint64_t durable_sequence, uint64_t replay_from);

// The frames a robot has sent and may have to send again: from the oldest one the server
// may need after a restart (FrameAccepted.replay_from) on. Frames the server has stored
// are kept only within a byte budget (the oldest go first: a restart then cuts the tracks
// they began); frames not yet stored are kept whatever they take. Safe to use from the
// stream's writer (Add, TakeFrom) and reader (Acknowledged) at once.
class KeptFrames {
 public:
  explicit KeptFrames(std::size_t max_replay_bytes) : max_replay_bytes_(max_replay_bytes) {}

  void Add(const v1::SensorFrame& frame);
  // Drops what an acknowledgement says the server will not need: the frames before its
  // resume point, then stored ones beyond the budget.
  void Acknowledged(const v1::FrameAccepted& accepted);
  // The highest durable_sequence acknowledged.
  uint64_t last_durable() const;
  // The kept frames from `resume_from` on, in order; they leave this store.
  std::deque<v1::SensorFrame> TakeFrom(uint64_t resume_from);
  std::size_t bytes() const;
  std::size_t size() const;

 private:
  void PopFront();  // mutex_ held

  const std::size_t max_replay_bytes_;
  mutable std::mutex mutex_;
  std::deque<v1::SensorFrame> frames_;  // guarded by mutex_
  std::size_t bytes_ = 0;               // guarded by mutex_
  uint64_t last_durable_ = 0;           // guarded by mutex_
};

}  // namespace semap::agent

#endif  // SEMAP_ROBOT_AGENT_KEPT_FRAMES_H_
