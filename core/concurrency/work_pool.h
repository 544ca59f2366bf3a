#ifndef SEMAP_CORE_CONCURRENCY_WORK_POOL_H_
#define SEMAP_CORE_CONCURRENCY_WORK_POOL_H_

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace semap {

// A fixed set of threads that run posted tasks in the order posted. The server's frames,
// stream ends and camera descriptions all run here, so the server's CPU use is bounded by
// the pool's size however many robots and sites there are.
class WorkPool {
 public:
  explicit WorkPool(int threads);
  // Runs what is still queued, then joins the threads.
  ~WorkPool();
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  void Post(std::function<void()> task);
  int threads() const { return static_cast<int>(threads_.size()); }

 private:
  void Run();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;  // last: started once everything above exists
};

// Tasks by key (a site), each key's run one at a time in the order posted, different
// keys in parallel on the pool. Each key holds at most `max_queued` tasks waiting beside
// the one running: a key that has them refuses more, so one busy site cannot take the
// memory or the pool's queue from the others. (The running one is not counted: a robot's
// next frame may arrive while the task that answered its last is finishing.)
class SerialQueues {
 public:
  // max_queued below 1 is taken as 1.
  SerialQueues(WorkPool& pool, std::size_t max_queued) : pool_(pool), max_queued_(std::max<std::size_t>(max_queued, 1)) {}
  SerialQueues(const SerialQueues&) = delete;
  SerialQueues& operator=(const SerialQueues&) = delete;
  // Waits for every key's tasks to have run.
  ~SerialQueues();

  // False (and the task not queued) when `key` already has max_queued tasks waiting.
  bool Post(const std::string& key, std::function<void()> task);
  std::size_t max_queued() const { return max_queued_; }
  // The tasks `key` holds, waiting or running.
  std::size_t queued(const std::string& key) const;
  // How many tasks have been refused, over all keys.
  uint64_t refused() const;

 private:
  void RunNext(const std::string& key);

  WorkPool& pool_;
  const std::size_t max_queued_;
  mutable std::mutex mutex_;
  std::condition_variable drained_;
  struct Queue {
    std::deque<std::function<void()>> waiting;
    bool scheduled = false;  // a RunNext of the key's is on the pool (queued or running)
    bool in_hand = false;    // a task of the key's is running
  };
  // Only keys with work have an entry: a key's entry goes with its last task.
  std::map<std::string, Queue> queues_;
  uint64_t refused_ = 0;
};

}  // namespace semap

#endif  // SEMAP_CORE_CONCURRENCY_WORK_POOL_H_
