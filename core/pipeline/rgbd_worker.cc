#include "core/pipeline/rgbd_worker.h"

#include <utility>

namespace semap {

RgbdWorker::RgbdWorker(const Options& options) : options_(options), extractor_(options.extractor) {
  if (options_.threaded) thread_ = std::thread([this] { Run(); });
}

RgbdWorker::~RgbdWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

RgbdWorker::Done RgbdWorker::Describe(Job job) const {
  return {std::move(job.stamp), extractor_.Extract(job.image)};
}

bool RgbdWorker::Submit(Job job) {
  if (!options_.threaded) {
    Done done = Describe(std::move(job));
    std::lock_guard<std::mutex> lock(mutex_);
    done_.push_back(std::move(done));
    return true;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_.size() >= options_.max_pending) {
      ++dropped_;
      return false;
    }
    pending_.push_back(std::move(job));
  }
  wake_.notify_one();
  return true;
}

std::vector<RgbdWorker::Done> RgbdWorker::TakeDone() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(done_, {});
}

void RgbdWorker::WaitIdle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return pending_.empty() && !busy_; });
}

uint64_t RgbdWorker::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

void RgbdWorker::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
    if (stopping_) return;
    Job job = std::move(pending_.front());
    pending_.pop_front();
    busy_ = true;
    lock.unlock();
    Done done = Describe(std::move(job));
    lock.lock();
    done_.push_back(std::move(done));
    busy_ = false;
    if (pending_.empty()) idle_.notify_all();
  }
}

}  // namespace semap
