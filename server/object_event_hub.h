#ifndef SEMAP_SERVER_OBJECT_EVENT_HUB_H_
#define SEMAP_SERVER_OBJECT_EVENT_HUB_H_

#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "semap/v1/objects.pb.h"

namespace semap::server {

// Hands each site's object events to its watchers. Publishing never waits for a watcher:
// each has a bounded queue, and one that falls behind by more than the bound is marked
// overflowed and given nothing more (its call then ends with RESOURCE_EXHAUSTED). A
// watcher is told that it has something (`on_ready`, on the publisher's thread, with no
// lock of the hub's held) and takes it with Pop.
class ObjectEventHub {
 public:
  explicit ObjectEventHub(std::size_t queue_limit) : queue_limit_(queue_limit) {}

  class Watcher {
   public:
    explicit Watcher(std::function<void()> on_ready) : on_ready_(std::move(on_ready)) {}
    // The oldest event not taken yet; false if there is none (or it overflowed).
    bool Pop(v1::ObjectEvent& event);
    bool overflowed() const;

   private:
    friend class ObjectEventHub;
    const std::function<void()> on_ready_;
    mutable std::mutex mutex_;
    std::deque<v1::ObjectEvent> queue_;
    bool overflowed_ = false;
  };

  std::shared_ptr<Watcher> Watch(const std::string& site_id, std::function<void()> on_ready);
  void Unwatch(const std::string& site_id, const std::shared_ptr<Watcher>& watcher);
  void Publish(const std::string& site_id, const std::vector<v1::ObjectEvent>& events);
  bool HasWatchers(const std::string& site_id) const;

 private:
  const std::size_t queue_limit_;
  mutable std::mutex mutex_;
  std::map<std::string, std::vector<std::shared_ptr<Watcher>>> watchers_;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_OBJECT_EVENT_HUB_H_
