#ifndef SEMAP_SERVER_STREAM_ROSTER_H_
#define SEMAP_SERVER_STREAM_ROSTER_H_

#include <chrono>
#include <cstddef>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <grpcpp/support/status.h>

namespace semap::server {

// The clock of waiting: seconds, steady.
inline double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A long-lived call (a robot's StreamFrames, a WatchEvents) that the server may end.
class LongCall {
 public:
  static constexpr double kNotWaiting = std::numeric_limits<double>::infinity();
  virtual ~LongCall() = default;
  // Since when (server clock, s) the call has waited on its peer: for a frame that a
  // robot does not send, or for an event that a watcher does not read. kNotWaiting while
  // the server owes the next step (a frame being processed, a watcher with nothing to say).
  virtual double WaitingOnPeerSince() const = 0;
  // Ends the call with `why` once the step in hand is done; the call leaves the roster
  // when it is done. `for_silence`: its peer stopped taking part, so a write the peer does
  // not read is cancelled rather than waited for.
  virtual void End(const grpc::Status& why, bool for_silence) = 0;
};

// The long calls of one kind the server serves, at most `max` at once. gRPC's callback API
// holds no thread for a call, but each holds memory and a stream of its connection, so
// the count is bounded; and since a client that opens a call and goes quiet must not keep
// others out for ever, a call that has waited on its peer for `idle_s` is ended, and one
// that has waited `yield_after_s` gives its place to a newcomer when all are taken.
class StreamRoster {
 public:
  struct Options {
    std::size_t max = 64;
    double idle_s = 30.0;
    double yield_after_s = 5.0;
    std::string what = "streams";  // in messages: "streams", "watchers"
    std::string flag = "--max-streams";
  };

  explicit StreamRoster(Options options) : options_(std::move(options)) {}
  StreamRoster(const StreamRoster&) = delete;
  StreamRoster& operator=(const StreamRoster&) = delete;

  // Admits `call` (OK), ending the longest-waiting member for it if all places are taken
  // and that one has waited yield_after_s; RESOURCE_EXHAUSTED otherwise.
  grpc::Status Join(const std::shared_ptr<LongCall>& call, double now);
  // Called by a call once it is done; a call ended to make room has left already.
  void Leave(const LongCall* call);
  // Ends the members that have waited on their peer for idle_s.
  void EndIdle(double now);
  // Ends every member (the server is stopping).
  void EndAll(const grpc::Status& why);
  std::size_t size() const;
  const Options& options() const { return options_; }

 private:
  // Takes the members `pick` chooses out of the roster; they are ended after the lock is
  // released, since ending a call may take the roster's lock again (Leave).
  template <typename Pick>
  std::vector<std::shared_ptr<LongCall>> TakeOut(Pick pick);

  struct Member {
    std::weak_ptr<LongCall> call;
    const LongCall* key;  // the call, to find it by once it is gone
  };
  const Options options_;
  mutable std::mutex mutex_;
  std::vector<Member> members_;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_STREAM_ROSTER_H_
