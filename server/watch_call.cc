#include "server/watch_call.h"

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

#include "server/conversions.h"

namespace semap::server {
namespace {

class WatchCall final : public grpc::ServerWriteReactor<v1::ObjectEvent>,
                        public LongCall,
                        public std::enable_shared_from_this<WatchCall> {
 public:
  WatchCall(const WatchShared& shared, grpc::CallbackServerContext* context, std::string site_id)
      : shared_(shared), context_(context), site_id_(std::move(site_id)) {}

  void Begin() {
    self_ = shared_from_this();  // before anything can call back
    // Joined without the mutex: the roster may end this call before the lock is taken.
    const grpc::Status joined = shared_.stopping
                                    ? grpc::Status(grpc::StatusCode::UNAVAILABLE, "semap-server is shutting down")
                                    : shared_.watchers.Join(self_, SteadySeconds());
    std::lock_guard<std::mutex> lock(mutex_);
    if (!joined.ok()) {
      FinishLocked(joined);
    } else if (!finished_) {
      shared_.pool.Post([self = shared_from_this()] { self->Attach(); });
    }
  }

  double WaitingOnPeerSince() const override { return waiting_since_.load(); }

  void End(const grpc::Status& why, bool for_silence) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!writing_) {
      FinishLocked(why);
      return;
    }
    if (!requested_end_) requested_end_ = why;
    if (for_silence) context_->TryCancel();  // a watcher that does not read never completes it
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard<std::mutex> lock(mutex_);
    writing_ = false;
    waiting_since_ = kNotWaiting;
    if (!ok) {
      FinishLocked(grpc::Status::CANCELLED);
      return;
    }
    WriteNextLocked();
  }

  // The watcher went away while nothing was being written (a write in hand fails instead).
  void OnCancel() override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!writing_) FinishLocked(grpc::Status::CANCELLED);
  }

  void OnDone() override {
    std::shared_ptr<WatchCall> last;  // released after the lock: it may be the last
    std::lock_guard<std::mutex> lock(mutex_);
    if (watcher_) shared_.registry.events().Unwatch(site_id_, watcher_);
    last = std::move(self_);
  }

 private:
  // On the pool: loads the site, so an unknown one is NOT_FOUND before anything is watched.
  void Attach() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (finished_) return;  // cancelled or ended before it was attached: nothing to load
    }
    const absl::Status known =
        shared_.registry.ReadSite(site_id_, [](const auto&, const auto&) { return absl::OkStatus(); });
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) return;
    if (!known.ok()) {
      FinishLocked(ToGrpcStatus(known));
      return;
    }
    std::weak_ptr<WatchCall> weak = weak_from_this();
    watcher_ = shared_.registry.events().Watch(site_id_, [weak] {
      if (std::shared_ptr<WatchCall> call = weak.lock()) call->OnEvents();
    });
    // The watch is in place: a client waiting for the initial metadata knows that every
    // event from now on reaches it (and that its place among --max-watchers is taken).
    StartSendInitialMetadata();
    WriteNextLocked();
  }

  void OnEvents() {
    std::lock_guard<std::mutex> lock(mutex_);
    WriteNextLocked();
  }

  void WriteNextLocked() {
    if (writing_ || finished_ || !watcher_) return;
    if (requested_end_) {
      FinishLocked(*requested_end_);
    } else if (shared_.stopping) {
      FinishLocked(grpc::Status(grpc::StatusCode::UNAVAILABLE, "semap-server is shutting down"));
    } else if (watcher_->Pop(current_)) {
      writing_ = true;
      waiting_since_ = SteadySeconds();
      StartWrite(&current_);
    } else if (watcher_->overflowed()) {
      FinishLocked(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                                "this watcher fell too far behind the site's object events (see --watch-queue); "
                                "call WatchEvents again and re-read with ListObjects"));
    }
  }

  void FinishLocked(const grpc::Status& status) {
    if (finished_) return;
    finished_ = true;
    shared_.watchers.Leave(this);  // its place is free once its status is on its way
    Finish(status);
  }

  // A copy: a queued Attach may run after the service object is gone (and then reads only
  // the registry, which outlives the pool's last task).
  const WatchShared shared_;
  grpc::CallbackServerContext* const context_;
  const std::string site_id_;
  mutable std::mutex mutex_;
  std::shared_ptr<WatchCall> self_;
  std::shared_ptr<ObjectEventHub::Watcher> watcher_;
  v1::ObjectEvent current_;  // the write in progress
  // Read by the roster without the mutex (the roster's lock is taken under it, in Finish).
  std::atomic<double> waiting_since_{kNotWaiting};
  bool writing_ = false, finished_ = false;
  std::optional<grpc::Status> requested_end_;
};

}  // namespace

grpc::ServerWriteReactor<v1::ObjectEvent>* StartWatch(const WatchShared& shared, grpc::CallbackServerContext* context,
                                                      const std::string& site_id) {
  auto call = std::make_shared<WatchCall>(shared, context, site_id);
  call->Begin();
  return call.get();
}

}  // namespace semap::server
