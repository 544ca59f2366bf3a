#ifndef SEMAP_SERVER_INGEST_SERVICE_H_
#define SEMAP_SERVER_INGEST_SERVICE_H_

#include <atomic>

#include "semap/v1/ingest.grpc.pb.h"
#include "server/access_policy.h"
#include "server/site_registry.h"
#include "server/stream_slots.h"

namespace semap::server {

// Ingest.StreamFrames: each frame is converted, processed by its site's pipeline, and
// answered with FrameAccepted or FrameRejected. One bad frame is one rejection; the
// stream goes on.
//
// It uses gRPC's synchronous API, a thread per open stream: a robot fleet is tens of
// streams, not thousands, and the blocking loop keeps reads, processing and writes in
// strict order, which is the ordering guarantee the pipeline needs.
class IngestService final : public v1::Ingest::Service {
 public:
  IngestService(SiteRegistry& registry, const std::atomic<bool>& stopping, const CallAuthoriser& auth,
                StreamSlots& slots)
      : registry_(registry), stopping_(stopping), auth_(auth), slots_(slots) {}

  grpc::Status StreamFrames(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::PerceptionEvent, v1::SensorFrame>* stream) override;

 private:
  SiteRegistry& registry_;
  const std::atomic<bool>& stopping_;
  const CallAuthoriser& auth_;
  StreamSlots& slots_;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_INGEST_SERVICE_H_
