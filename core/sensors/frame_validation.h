#ifndef SEMAP_CORE_SENSORS_FRAME_VALIDATION_H_
#define SEMAP_CORE_SENSORS_FRAME_VALIDATION_H_

#include <cstddef>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// Limits a frame must respect to be processed at all. Anything outside them is a client
// bug or an attack, never a reading, so it is rejected with a message naming the rule.
struct FrameLimits {
  std::size_t max_beams = 100000;        // a 0.01 degree full-turn scanner has 36000
  double max_range_m = 1000.0;           // no indoor laser reaches further
  double max_abs_coordinate_m = 1.0e6;   // poses beyond 1000 km are not a building
  uint32_t max_image_side_px = 4096;
  std::size_t max_id_length = 128;
};

// Checks every field of a frame against the rules of the v1 contract (proto/semap/v1/
// ingest.proto). Returns INVALID_ARGUMENT with a message that names the first offending
// field and the rule it breaks, e.g. "scan.ranges[12] is nan; ranges must be finite".
// Checks that need the session's history (sequence order) belong to the pipeline.
absl::Status ValidateFrame(const SensorFrame& frame, const FrameLimits& limits = {});

// Site ids name rows, files and log lines: 1 to 64 characters of [A-Za-z0-9_.-].
absl::Status ValidateSiteId(absl::string_view site_id);

}  // namespace semap

#endif  // SEMAP_CORE_SENSORS_FRAME_VALIDATION_H_
