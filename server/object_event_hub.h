#ifndef SEMAP_SERVER_OBJECT_EVENT_HUB_H_
#define SEMAP_SERVER_OBJECT_EVENT_HUB_H_

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "semap/v1/objects.pb.h"

namespace semap::server {

// Hands each site's object events to its watchers. Publishing never waits for a watcher:
// each has a bounded queue, and one that falls behind by more than the bound is marked
// overflowed and given nothing more (its call then ends with RESOURCE_EXHAUSTED).
class ObjectEventHub {
 public:
  explicit ObjectEventHub(std::size_t queue_limit) : queue_limit_(queue_limit) {}

  class Watcher {
   public:
    // Waits up to `wait` for the next event; false if none came (or it overflowed).
    bool Next(v1::ObjectEvent& event, std::chrono::milliseconds wait);
    bool overflowed() const;

   private:
    friend class ObjectEventHub;
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<v1::ObjectEvent> queue_;
    bool overflowed_ = false;
  };

  std::shared_ptr<Watcher> Watch(const std::string& site_id);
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
