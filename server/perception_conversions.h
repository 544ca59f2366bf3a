#ifndef SEMAP_SERVER_PERCEPTION_CONVERSIONS_H_
#define SEMAP_SERVER_PERCEPTION_CONVERSIONS_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "semap/v1/ingest.pb.h"
#include "server/site_registry.h"

namespace semap::server {

// FrameRejected for the frame `sequence`.
v1::PerceptionEvent Rejection(uint64_t sequence, const absl::Status& status);

// What a frame caused, after its FrameAccepted: the tracks it started, its detections
// (each on a track announced by then), and the tracks that ended.
std::vector<v1::PerceptionEvent> Perceptions(const FrameResult& frame,
                                             const std::map<ObjectId, std::string>& labels);

// FrameAccepted: where the frame was placed, and what of the session is stored.
v1::PerceptionEvent Acceptance(const IngestResult& result);

}  // namespace semap::server

#endif  // SEMAP_SERVER_PERCEPTION_CONVERSIONS_H_
