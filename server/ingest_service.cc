#include "server/ingest_service.h"

#include <atomic>
#include <deque>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include "absl/strings/str_cat.h"
#include "server/conversions.h"
#include "server/perception_conversions.h"
#include "server/site_routing.h"

namespace semap::server {
namespace {

// What a stream has fed, and the first failure to store it.
struct Fed {
  std::set<std::string> sites;
  std::set<std::pair<std::string, std::string>> sessions;  // site, session
  absl::Status storage;
  std::string routed_site;  // the site the router header names, if any
  void Failed(const absl::Status& status) {
    if (storage.ok()) storage = status;
  }
};

// One frame of a stream: converted, ingested, answered.
std::vector<v1::PerceptionEvent> HandleFrame(SiteRegistry& registry, const v1::SensorFrame& wire, Fed& fed) {
  std::vector<v1::PerceptionEvent> events;
  const SensorFrame frame = FromProto(wire);
  absl::StatusOr<IngestResult> result = registry.Ingest(frame);
  if (!result.ok()) {
    events.push_back(Rejection(wire.sequence(), ExplainRouting(result.status(), fed.routed_site, wire.site_id())));
    return events;
  }
  fed.sites.insert(frame.site_id);
  fed.sessions.emplace(frame.site_id, frame.session_id);
  if (!result->storage.ok()) fed.Failed(result->storage);
  events.push_back(Acceptance(*result));
  for (v1::PerceptionEvent& e : Perceptions(result->frame, result->labels)) events.push_back(std::move(e));
  return events;
}

// A stream's end is its sessions' end: their open tracks end and are learned, what the
// stream fed is stored, and the robot, if still reading, is told what became of them.
std::vector<v1::PerceptionEvent> EndSessions(SiteRegistry& registry, Fed& fed) {
  std::vector<v1::PerceptionEvent> events;
  for (const auto& [site, session] : fed.sessions) {
    absl::StatusOr<IngestResult> ended = registry.EndSessionTracks(site, session);
    if (!ended.ok()) {
      std::cerr << "semap-server: ending the tracks of session '" << session << "' failed: " << ended.status()
                << "\n";
      continue;
    }
    if (!ended->storage.ok()) fed.Failed(ended->storage);
    for (v1::PerceptionEvent& e : Perceptions(ended->frame, ended->labels)) events.push_back(std::move(e));
  }
  // Stored before the call ends, so a robot that saw its stream close cleanly can rely on it.
  for (const std::string& site : fed.sites) {
    if (absl::Status s = registry.Flush(site); !s.ok()) {
      std::cerr << "semap-server: storing site '" << site << "' at stream end failed: " << s << "\n";
      fed.Failed(s);
    }
  }
  return events;
}

// A store that failed ends the stream so that the robot keeps what it sent: everything
// after durable_sequence, to send again once the server can store it.
grpc::Status StorageFailure(const absl::Status& failure) {
  return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                      absl::StrCat("semap-server could not store what this stream sent (", failure.message(),
                                   "); frames after the last FrameAccepted.durable_sequence are not durable: keep "
                                   "them and resume after durable_sequence"));
}

grpc::Status ShuttingDown() {
  return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                      "semap-server is shutting down; reconnect and resume after durable_sequence");
}

grpc::Status SiteBusy(const std::string& site, std::size_t queued) {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      absl::StrCat("site '", site, "' has ", queued,
                                   " frames of other streams waiting (--site-queue); back off, reconnect and "
                                   "resume after durable_sequence"));
}

// A call refused before it started.
class RefusedStream final : public grpc::ServerBidiReactor<v1::SensorFrame, v1::PerceptionEvent> {
 public:
  explicit RefusedStream(const grpc::Status& why) { Finish(why); }
  void OnDone() override { delete this; }
};

// One robot's stream. Its steps follow one another (read, process, write the answers,
// read again), each started by the last one's completion; the mutex guards the state
// those completions, the pool's tasks and the roster share. It keeps itself alive
// (self_) until gRPC is done with it, and each task of the pool holds it too.
class FrameStream final : public grpc::ServerBidiReactor<v1::SensorFrame, v1::PerceptionEvent>,
                          public LongCall,
                          public std::enable_shared_from_this<FrameStream> {
 public:
  FrameStream(const IngestService::Shared& shared, grpc::CallbackServerContext* context)
      : shared_(shared), context_(context) {
    fed_.routed_site = RoutedSite(*context);
  }

  void Begin() {
    self_ = shared_from_this();  // before anything can call back
    // Joined without the mutex: joining may end another stream, and the roster may end
    // this one before the lock below is taken (then requested_end_ says why).
    const grpc::Status joined = shared_.stopping ? ShuttingDown() : shared_.streams.Join(self_, SteadySeconds());
    std::lock_guard<std::mutex> lock(mutex_);
    if (!joined.ok()) {
      FinishLocked(joined);
    } else if (requested_end_) {
      BeginEndLocked(*requested_end_);
    } else {
      ReadLocked();
    }
  }

  double WaitingOnPeerSince() const override { return waiting_since_.load(); }

  void End(const grpc::Status& why, bool for_silence) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) return;
    if (!requested_end_) requested_end_ = why;
    if (writing_ && for_silence) {
      // A robot that does not read would never complete the write, not even one of the
      // stream's last answers: the call is cancelled (the robot sees CANCELLED).
      context_->TryCancel();
    } else if (reading_ && !ending_) {
      BeginEndLocked(why);  // the pending read fails once the call is finished
    }  // else: a frame in hand ends the stream once its answers are written
  }

  void OnReadDone(bool ok) override {
    std::lock_guard<std::mutex> lock(mutex_);
    reading_ = false;
    waiting_since_ = kNotWaiting;
    if (ending_) return;  // the read pending when the stream was ended
    if (!ok) {
      BeginEndLocked(context_->IsCancelled() ? grpc::Status::CANCELLED : grpc::Status::OK);
      return;
    }
    const std::string site = wire_.site_id();
    auto process = [self = shared_from_this(), wire = std::move(wire_)] { self->Process(wire); };
    if (!shared_.site_queues.Post(site, std::move(process))) {
      BeginEndLocked(SiteBusy(site, shared_.site_queues.max_queued()));
    }
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard<std::mutex> lock(mutex_);
    writing_ = false;
    waiting_since_ = kNotWaiting;
    if (!ok) {
      write_broken_ = true;  // the robot went away
      if (!ending_) then_ = Then::kEndStream;
    }
    ContinueLocked();
  }

  void OnDone() override {
    std::shared_ptr<FrameStream> last;  // released after the lock: it may be the last
    std::lock_guard<std::mutex> lock(mutex_);
    last = std::move(self_);  // the pool's tasks may hold the stream a little longer
  }

 private:
  enum class Then { kRead, kEndStream, kFinish };  // once the answers in hand are written

  // On the pool, in the site's serial queue.
  void Process(const v1::SensorFrame& wire) {
    std::vector<v1::PerceptionEvent> answers = HandleFrame(shared_.registry, wire, fed_);
    std::lock_guard<std::mutex> lock(mutex_);
    for (v1::PerceptionEvent& e : answers) outbox_.push_back(std::move(e));
    // The robot must know at once that it has to keep its frames.
    then_ = fed_.storage.ok() ? Then::kRead : Then::kEndStream;
    ContinueLocked();
  }

  // On the pool: the sessions' end, then the status.
  void EndStream(grpc::Status why) {
    std::vector<v1::PerceptionEvent> answers = EndSessions(shared_.registry, fed_);
    const grpc::Status status = !fed_.storage.ok() ? StorageFailure(fed_.storage) : shared_.stopping ? ShuttingDown() : why;
    std::lock_guard<std::mutex> lock(mutex_);
    for (v1::PerceptionEvent& e : answers) outbox_.push_back(std::move(e));
    then_ = Then::kFinish;
    finish_status_ = status;
    ContinueLocked();
  }

  // Writes the next answer in hand, or takes the step that follows them.
  void ContinueLocked() {
    if (writing_) return;
    if (write_broken_) outbox_.clear();
    if (!outbox_.empty()) {
      current_ = std::move(outbox_.front());
      outbox_.pop_front();
      writing_ = true;
      waiting_since_ = SteadySeconds();
      // Not buffered (WriteOptions::set_buffer_hint): a buffered first write holds back the
      // stream's initial metadata, and that write never completed (a resumed robot's first
      // frame, with several answers, hung the stream).
      StartWrite(&current_);
      return;
    }
    switch (then_) {
      case Then::kRead:
        if (requested_end_) {
          BeginEndLocked(*requested_end_);
        } else if (shared_.stopping) {
          BeginEndLocked(ShuttingDown());
        } else {
          ReadLocked();
        }
        return;
      case Then::kEndStream: BeginEndLocked(requested_end_.value_or(grpc::Status::OK)); return;
      case Then::kFinish: FinishLocked(finish_status_); return;
    }
  }

  void ReadLocked() {
    reading_ = true;
    waiting_since_ = SteadySeconds();
    StartRead(&wire_);
  }

  void BeginEndLocked(const grpc::Status& why) {
    if (ending_) return;
    ending_ = true;
    shared_.pool.Post([self = shared_from_this(), why] { self->EndStream(why); });
  }

  void FinishLocked(const grpc::Status& status) {
    if (finished_) return;
    finished_ = true;
    shared_.streams.Leave(this);  // its place is free once its status is on its way
    ending_ = true;
    Finish(status);
  }

  // A copy, though what it refers to (the rosters, queues and flag of main's Run) lives
  // only as long as the server: safe, since every task of a stream ends at or before its
  // Finish, and the server is not destroyed before every call's OnDone.
  const IngestService::Shared shared_;
  grpc::CallbackServerContext* const context_;
  Fed fed_;  // touched by one task at a time: the stream's steps follow one another
  mutable std::mutex mutex_;
  std::shared_ptr<FrameStream> self_;
  v1::SensorFrame wire_;            // the read in progress
  v1::PerceptionEvent current_;     // the write in progress
  std::deque<v1::PerceptionEvent> outbox_;
  // Read by the roster without the mutex (the roster's lock is taken under it, in Finish).
  std::atomic<double> waiting_since_{kNotWaiting};
  bool reading_ = false, writing_ = false, write_broken_ = false;
  bool ending_ = false, finished_ = false;
  Then then_ = Then::kRead;
  std::optional<grpc::Status> requested_end_;
  grpc::Status finish_status_;
};

}  // namespace

grpc::ServerBidiReactor<v1::SensorFrame, v1::PerceptionEvent>* IngestService::StreamFrames(
    grpc::CallbackServerContext* context) {
  if (grpc::Status denied = shared_.auth.Authorise(*context, Permission::kIngest); !denied.ok()) {
    return new RefusedStream(denied);
  }
  auto stream = std::make_shared<FrameStream>(shared_, context);
  stream->Begin();
  return stream.get();
}

}  // namespace semap::server
