#include "server/object_event_hub.h"

#include <algorithm>

namespace semap::server {

bool ObjectEventHub::Watcher::Pop(v1::ObjectEvent& event) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (queue_.empty() || overflowed_) return false;
  event = std::move(queue_.front());
  queue_.pop_front();
  return true;
}

bool ObjectEventHub::Watcher::overflowed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return overflowed_;
}

std::shared_ptr<ObjectEventHub::Watcher> ObjectEventHub::Watch(const std::string& site_id,
                                                               std::function<void()> on_ready) {
  auto watcher = std::make_shared<Watcher>(std::move(on_ready));
  std::lock_guard<std::mutex> lock(mutex_);
  watchers_[site_id].push_back(watcher);
  return watcher;
}

void ObjectEventHub::Unwatch(const std::string& site_id, const std::shared_ptr<Watcher>& watcher) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = watchers_.find(site_id);
  if (it == watchers_.end()) return;
  std::erase(it->second, watcher);
  if (it->second.empty()) watchers_.erase(it);
}

void ObjectEventHub::Publish(const std::string& site_id, const std::vector<v1::ObjectEvent>& events) {
  if (events.empty()) return;
  std::vector<std::shared_ptr<Watcher>> told;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = watchers_.find(site_id);
    if (it == watchers_.end()) return;
    for (const std::shared_ptr<Watcher>& w : it->second) {
      std::lock_guard<std::mutex> watcher_lock(w->mutex_);
      if (w->overflowed_) continue;
      if (w->queue_.size() + events.size() > queue_limit_) {
        w->overflowed_ = true;
        w->queue_.clear();
      } else {
        w->queue_.insert(w->queue_.end(), events.begin(), events.end());
      }
      told.push_back(w);
    }
  }
  // Outside the locks: a watcher's call starts its write from here, and may be ending.
  for (const std::shared_ptr<Watcher>& w : told) w->on_ready_();
}

bool ObjectEventHub::HasWatchers(const std::string& site_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return watchers_.contains(site_id);
}

}  // namespace semap::server
