#ifndef SEMAP_ROBOT_AGENT_FRAME_TO_PROTO_H_
#define SEMAP_ROBOT_AGENT_FRAME_TO_PROTO_H_

#include "core/sensors/sensor_frame.h"
#include "semap/v1/ingest.pb.h"

namespace semap::agent {

// A sensor source's frame as it goes on the wire.
v1::SensorFrame ToProto(const SensorFrame& frame);

}  // namespace semap::agent

#endif  // SEMAP_ROBOT_AGENT_FRAME_TO_PROTO_H_
