// Any bytes as a SensorFrame off the wire: parsed, converted and validated as the server
// does, and, when valid, checked against a small map's extent and mapped. Nothing may
// crash, hang or allocate more than the frame's own limits allow.

#include <cstddef>
#include <cstdint>

#include <google/protobuf/stubs/logging.h>

#include "core/mapping/static_map.h"
#include "core/sensors/frame_validation.h"
#include "server/conversions.h"

// Protobuf logs every string field that is not UTF-8; the fuzzer makes millions.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  semap::v1::SensorFrame wire;
  if (!wire.ParseFromArray(data, static_cast<int>(size))) return 0;
  const semap::SensorFrame frame = semap::server::FromProto(wire);
  if (!semap::ValidateFrame(frame).ok() || !frame.scan) return 0;
  semap::StaticMap::Options options;
  options.max_side_m = 50.0;  // keeps each input's map small
  semap::StaticMap map(options);
  if (map.CheckExtent(frame.odometry, *frame.scan, "odometry").ok()) map.InsertScan(frame.odometry, *frame.scan);
  return 0;
}
