#ifndef SEMAP_SERVER_INGEST_SERVICE_H_
#define SEMAP_SERVER_INGEST_SERVICE_H_

#include <atomic>

#include "core/concurrency/work_pool.h"
#include "semap/v1/ingest.grpc.pb.h"
#include "server/access_policy.h"
#include "server/site_registry.h"
#include "server/stream_roster.h"

namespace semap::server {

// Ingest.StreamFrames: each frame is converted, processed by its site's pipeline, and
// answered with FrameAccepted or FrameRejected. One bad frame is one rejection; the
// stream goes on.
//
// On gRPC's callback API: a stream holds no thread. A stream has one frame in hand at a
// time (the next is read once the last one's answers are written), so a robot that sends
// faster than its site is served is slowed by HTTP/2 flow control; frames are processed
// on the server's work pool, a site's in the order they arrive (its serial queue) and
// sites in parallel. A site whose queue holds `site_queues.max_queued()` frames of other
// streams ends a stream that brings another with RESOURCE_EXHAUSTED.
class IngestService final : public v1::Ingest::CallbackService {
 public:
  struct Shared {
    SiteRegistry& registry;
    const std::atomic<bool>& stopping;
    const CallAuthoriser& auth;
    StreamRoster& streams;
    WorkPool& pool;           // stream ends (stores, learning) run here
    SerialQueues& site_queues;  // frames, by site, on the same pool
  };

  explicit IngestService(const Shared& shared) : shared_(shared) {}

  grpc::ServerBidiReactor<v1::SensorFrame, v1::PerceptionEvent>* StreamFrames(
      grpc::CallbackServerContext* context) override;

 private:
  const Shared shared_;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_INGEST_SERVICE_H_
