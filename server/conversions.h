#ifndef SEMAP_SERVER_CONVERSIONS_H_
#define SEMAP_SERVER_CONVERSIONS_H_

// Wire <-> core translation, in one place, so that neither core/ nor the handlers know
// the other's types.

#include <grpcpp/support/status.h>

#include "core/geometry/pose2.h"
#include "core/pipeline/site_pipeline.h"
#include "core/sensors/sensor_frame.h"
#include "semap/v1/ingest.pb.h"
#include "semap/v1/maps.pb.h"
#include "storage/site_repository.h"

namespace semap::server {

// absl codes are gRPC codes, one to one.
grpc::Status ToGrpcStatus(const absl::Status& status);

// The frame as it came; ValidateFrame says whether it is acceptable (a missing scan is,
// with rgbd or map_pose).
SensorFrame FromProto(const v1::SensorFrame& frame);

Pose2 FromProto(const v1::Pose2D& pose);
v1::Pose2D ToProto(const Pose2& pose);
v1::SessionInfo ToProto(const SessionRecord& session);

}  // namespace semap::server

#endif  // SEMAP_SERVER_CONVERSIONS_H_
