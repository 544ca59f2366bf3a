#include "robot-agent/kept_frames.h"

#include <algorithm>

namespace semap::agent {

uint64_t ResumeFrom(uint64_t durable_sequence, uint64_t replay_from) {
  return replay_from != 0 ? replay_from : durable_sequence + 1;
}

void KeptFrames::Add(const v1::SensorFrame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  bytes_ += frame.ByteSizeLong();
  frames_.push_back(frame);
}

void KeptFrames::Acknowledged(const v1::FrameAccepted& accepted) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_durable_ = std::max(last_durable_, accepted.durable_sequence());
  const uint64_t keep_from = ResumeFrom(accepted.durable_sequence(), accepted.replay_from());
  while (!frames_.empty() && frames_.front().sequence() < keep_from) PopFront();
  while (!frames_.empty() && bytes_ > max_replay_bytes_ && frames_.front().sequence() <= accepted.durable_sequence()) {
    PopFront();
  }
}

uint64_t KeptFrames::last_durable() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_durable_;
}

std::deque<v1::SensorFrame> KeptFrames::TakeFrom(uint64_t resume_from) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::deque<v1::SensorFrame> taken;
  for (v1::SensorFrame& f : frames_) {
    if (f.sequence() >= resume_from) taken.push_back(std::move(f));
  }
  frames_.clear();
  bytes_ = 0;
  return taken;
}

std::size_t KeptFrames::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

std::size_t KeptFrames::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_.size();
}

void KeptFrames::PopFront() {
  bytes_ -= frames_.front().ByteSizeLong();
  frames_.pop_front();
}

}  // namespace semap::agent
