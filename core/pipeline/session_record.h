#ifndef SEMAP_CORE_PIPELINE_SESSION_RECORD_H_
#define SEMAP_CORE_PIPELINE_SESSION_RECORD_H_

#include <cstdint>
#include <limits>
#include <string>

namespace semap {

// What the site knows of one robot run.
struct SessionRecord {
  std::string session_id;
  std::string robot_id;
  double started_at = 0.0;     // server clock, Unix seconds, first accepted frame
  double last_frame_at = 0.0;  // server clock, last accepted frame
  uint64_t frames_accepted = 0;
  uint64_t frames_rejected = 0;
  uint64_t last_sequence = 0;  // last accepted
  double last_timestamp = -std::numeric_limits<double>::infinity();  // robot clock
};

}  // namespace semap

#endif  // SEMAP_CORE_PIPELINE_SESSION_RECORD_H_
