#include "core/pipeline/rgbd_worker.h"

#include <utility>

namespace semap {

RgbdWorker::RgbdWorker(const Options& options)
    : options_(options), shared_(std::make_shared<Shared>(options.extractor)) {}

RgbdWorker::~RgbdWorker() {
  std::unique_lock<std::mutex> lock(shared_->mutex);
  shared_->stopping = true;
  shared_->pending.clear();
  // A frame being described reads nothing of the worker's, but its result would be
  // lost: waiting for it keeps the worker's end simple to reason about.
  shared_->idle.wait(lock, [this] { return !shared_->describing; });
}

void RgbdWorker::DescribePending(Shared& shared, std::unique_lock<std::mutex>& lock) {
  while (true) {
    shared.idle.wait(lock, [&] { return !shared.describing; });
    if (shared.stopping || shared.pending.empty()) return;
    Job job = std::move(shared.pending.front());
    shared.pending.pop_front();
    shared.describing = true;
    lock.unlock();
    Done done{std::move(job.stamp), shared.extractor.Extract(job.image)};
    lock.lock();
    shared.done.push_back(std::move(done));
    shared.describing = false;
    shared.idle.notify_all();
  }
}

bool RgbdWorker::Submit(Job job) {
  std::unique_lock<std::mutex> lock(shared_->mutex);
  if (options_.pool == nullptr) {
    DescribeHere(std::move(job), lock);
    return true;
  }
  if (shared_->pending.size() >= options_.max_pending) {
    if (!options_.describe_when_full) {
      ++shared_->dropped;
      return false;
    }
    DescribeHere(std::move(job), lock);
    return true;
  }
  shared_->pending.push_back(std::move(job));
  if (shared_->scheduled) return true;
  shared_->scheduled = true;
  lock.unlock();
  options_.pool->Post([shared = shared_] {
    std::unique_lock<std::mutex> task_lock(shared->mutex);
    DescribePending(*shared, task_lock);
    shared->scheduled = false;
  });
  return true;
}

void RgbdWorker::Describe(Job job) {
  std::unique_lock<std::mutex> lock(shared_->mutex);
  DescribeHere(std::move(job), lock);
}

void RgbdWorker::DescribeHere(Job job, std::unique_lock<std::mutex>& lock) {
  shared_->pending.push_back(std::move(job));
  DescribePending(*shared_, lock);
}

std::vector<RgbdWorker::Done> RgbdWorker::TakeDone() {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  return std::exchange(shared_->done, {});
}

void RgbdWorker::WaitIdle() {
  std::unique_lock<std::mutex> lock(shared_->mutex);
  DescribePending(*shared_, lock);
}

uint64_t RgbdWorker::dropped() const {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->dropped;
}

}  // namespace semap
