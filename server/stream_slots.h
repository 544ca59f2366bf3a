#ifndef SEMAP_SERVER_STREAM_SLOTS_H_
#define SEMAP_SERVER_STREAM_SLOTS_H_

#include <atomic>
#include <cstddef>
#include <optional>

namespace semap::server {

// How many long-lived calls (StreamFrames, WatchEvents) the server serves at once: each
// holds a thread of gRPC's synchronous server for as long as it lasts.
class StreamSlots {
 public:
  // Holds one slot while it lives.
  class Held {
   public:
    explicit Held(std::atomic<std::size_t>& in_use) : in_use_(&in_use) {}
    Held(Held&& other) noexcept : in_use_(std::exchange(other.in_use_, nullptr)) {}
    Held(const Held&) = delete;
    Held& operator=(const Held&) = delete;
    Held& operator=(Held&&) = delete;
    ~Held() {
      if (in_use_) in_use_->fetch_sub(1);
    }

   private:
    std::atomic<std::size_t>* in_use_;
  };

  explicit StreamSlots(std::size_t max) : max_(max) {}

  // A slot, or nothing if all are taken.
  std::optional<Held> Take() {
    std::size_t n = in_use_.load();
    do {
      if (n >= max_) return std::nullopt;
    } while (!in_use_.compare_exchange_weak(n, n + 1));
    return Held(in_use_);
  }
  std::size_t max() const { return max_; }

 private:
  const std::size_t max_;
  std::atomic<std::size_t> in_use_{0};
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_STREAM_SLOTS_H_
