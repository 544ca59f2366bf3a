#include "core/concurrency/work_pool.h"

#include <algorithm>
#include <utility>

namespace semap {

WorkPool::WorkPool(int threads) {
  const int count = std::max(threads, 1);
  threads_.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) threads_.emplace_back([this] { Run(); });
}

WorkPool::~WorkPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkPool::Post(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tasks_.push_back(std::move(task));
  }
  wake_.notify_one();
}

void WorkPool::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
    if (tasks_.empty()) return;  // stopping, and nothing left to run
    std::function<void()> task = std::move(tasks_.front());
    tasks_.pop_front();
    lock.unlock();
    task();
    lock.lock();
  }
}

SerialQueues::~SerialQueues() {
  std::unique_lock<std::mutex> lock(mutex_);
  drained_.wait(lock, [this] { return queues_.empty(); });
}

bool SerialQueues::Post(const std::string& key, std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Queue& queue = queues_[key];
    if (queue.waiting.size() >= max_queued_) {
      ++refused_;
      return false;
    }
    queue.waiting.push_back(std::move(task));
    if (queue.scheduled) return true;  // the key's running task posts the next
    queue.scheduled = true;
  }
  pool_.Post([this, key] { RunNext(key); });
  return true;
}

uint64_t SerialQueues::refused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

std::size_t SerialQueues::queued(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = queues_.find(key);
  return it == queues_.end() ? 0 : it->second.waiting.size() + (it->second.in_hand ? 1 : 0);
}

// Runs the key's oldest task, then hands the key's next one to the pool (rather than
// running it here), so a busy key shares the pool's threads with the others.
void SerialQueues::RunNext(const std::string& key) {
  std::function<void()> task;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Queue& queue = queues_[key];
    task = std::move(queue.waiting.front());
    queue.waiting.pop_front();
    queue.in_hand = true;
  }
  task();
  std::unique_lock<std::mutex> lock(mutex_);
  auto it = queues_.find(key);
  it->second.in_hand = false;
  if (it->second.waiting.empty()) {
    queues_.erase(it);
    if (queues_.empty()) drained_.notify_all();
    return;
  }
  lock.unlock();
  pool_.Post([this, key] { RunNext(key); });
}

}  // namespace semap
