#include "server/ingest_service.h"

#include <iostream>
#include <set>

#include "server/conversions.h"

namespace semap::server {
namespace {

v1::PerceptionEvent Rejection(uint64_t sequence, const absl::Status& status) {
  v1::PerceptionEvent event;
  v1::FrameRejected* rejected = event.mutable_frame_rejected();
  rejected->set_sequence(sequence);
  rejected->set_code(static_cast<int32_t>(status.code()));
  rejected->set_reason(std::string(status.message()));
  return event;
}

v1::PerceptionEvent Acceptance(const IngestResult& result) {
  v1::PerceptionEvent event;
  v1::FrameAccepted* accepted = event.mutable_frame_accepted();
  accepted->set_sequence(result.frame.sequence);
  *accepted->mutable_map_pose() = ToProto(result.frame.map_from_robot);
  switch (result.frame.placement) {
    case Placement::kOdometryAsMapFrame:
      accepted->set_source(v1::LOCALISATION_SOURCE_ODOMETRY_AS_MAP_FRAME);
      break;
  }
  accepted->set_confidence(0.0);  // no localiser: no confidence to report
  accepted->set_durable_sequence(result.durable_sequence);
  return event;
}

}  // namespace

grpc::Status IngestService::StreamFrames(
    grpc::ServerContext* context, grpc::ServerReaderWriter<v1::PerceptionEvent, v1::SensorFrame>* stream) {
  std::set<std::string> sites_fed;
  auto flush_fed_sites = [&] {
    for (const std::string& site : sites_fed) {
      if (absl::Status s = registry_.Flush(site); !s.ok()) {
        std::cerr << "semap-server: storing site '" << site << "' at stream end failed: " << s << "\n";
      }
    }
  };
  v1::SensorFrame wire;
  while (!stopping_ && stream->Read(&wire)) {
    v1::PerceptionEvent event;
    absl::StatusOr<SensorFrame> frame = FromProto(wire);
    if (!frame.ok()) {
      registry_.CountUnreadableFrame(wire.site_id(), wire.session_id());
      event = Rejection(wire.sequence(), frame.status());
    } else {
      absl::StatusOr<IngestResult> result = registry_.Ingest(*frame);
      if (result.ok()) {
        sites_fed.insert(frame->site_id);
        event = Acceptance(*result);
      } else {
        event = Rejection(wire.sequence(), result.status());
      }
    }
    if (!stream->Write(event)) break;  // the robot went away
  }
  // What a finished stream sent is stored before the call ends, so a robot that saw its
  // stream close cleanly can rely on it.
  flush_fed_sites();
  if (stopping_) {
    return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                        "semap-server is shutting down; reconnect and resume after durable_sequence");
  }
  if (context->IsCancelled()) return grpc::Status::CANCELLED;
  return grpc::Status::OK;
}

}  // namespace semap::server
