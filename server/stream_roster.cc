#include "server/stream_roster.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace semap::server {
namespace {

grpc::Status Idle(const StreamRoster::Options& options, double waited_s) {
  return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                      absl::StrCat("semap-server ended this call: its peer was silent for ", waited_s,
                                   " s (--stream-idle-s ", options.idle_s, "); reconnect to go on"));
}

grpc::Status Yielded(const StreamRoster::Options& options, double waited_s) {
  return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                      absl::StrCat("semap-server ended this call for a new one: all ", options.max, " ",
                                   options.what, " (", options.flag, ") were taken and its peer had been silent for ",
                                   waited_s, " s (--yield-silent-s ", options.yield_after_s, "); reconnect to go on"));
}

}  // namespace

template <typename Pick>
std::vector<std::shared_ptr<LongCall>> StreamRoster::TakeOut(Pick pick) {
  std::vector<std::shared_ptr<LongCall>> taken;
  for (std::size_t i = 0; i < members_.size();) {
    std::shared_ptr<LongCall> call = members_[i].call.lock();
    if (call && pick(*call)) {
      taken.push_back(std::move(call));
      members_.erase(members_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  return taken;
}

grpc::Status StreamRoster::Join(const std::shared_ptr<LongCall>& call, double now) {
  std::shared_ptr<LongCall> yielding;
  double waited_s = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (members_.size() >= options_.max) {
      std::size_t longest = members_.size();
      double since = LongCall::kNotWaiting;
      for (std::size_t i = 0; i < members_.size(); ++i) {
        std::shared_ptr<LongCall> member = members_[i].call.lock();
        if (member && member->WaitingOnPeerSince() < since) {
          since = member->WaitingOnPeerSince();
          longest = i;
        }
      }
      waited_s = now - since;
      if (longest == members_.size() || waited_s < options_.yield_after_s) {
        return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                            absl::StrCat("semap-server serves at most ", options_.max, " ", options_.what,
                                         " at once (", options_.flag, "); retry when one has ended"));
      }
      yielding = members_[longest].call.lock();
      members_.erase(members_.begin() + static_cast<std::ptrdiff_t>(longest));
    }
    members_.push_back({call, call.get()});
  }
  if (yielding) yielding->End(Yielded(options_, waited_s), true);
  return grpc::Status::OK;
}

void StreamRoster::Leave(const LongCall* call) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::erase_if(members_, [call](const Member& member) { return member.key == call; });
}

void StreamRoster::EndIdle(double now) {
  std::vector<std::shared_ptr<LongCall>> idle;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    idle = TakeOut([&](const LongCall& call) { return now - call.WaitingOnPeerSince() >= options_.idle_s; });
  }
  for (const std::shared_ptr<LongCall>& call : idle) call->End(Idle(options_, now - call->WaitingOnPeerSince()), true);
}

void StreamRoster::EndAll(const grpc::Status& why) {
  std::vector<std::shared_ptr<LongCall>> all;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    all = TakeOut([](const LongCall&) { return true; });
  }
  for (const std::shared_ptr<LongCall>& call : all) call->End(why, false);
}

std::size_t StreamRoster::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return members_.size();
}

}  // namespace semap::server
