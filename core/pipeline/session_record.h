#ifndef SEMAP_CORE_PIPELINE_SESSION_RECORD_H_
#define SEMAP_CORE_PIPELINE_SESSION_RECORD_H_

#include <cstdint>
#include <limits>
#include <string>

#include "core/geometry/pose2.h"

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
  // What placing its next frame needs, so that a session goes on where it was after a
  // restart: whether it defined the map frame (then its odometry is the map frame), and
  // its last placement of the odometry frame in the map, if it had one.
  bool defines_map_frame = false;
  bool placed = false;
  Pose2 map_from_odom;
  // Whether the last accepted frame was placed (localised, or in the defining session):
  // a restart resumes tracking from map_from_odom rather than searching around it.
  bool tracking = false;
  // The first frame of the oldest track open after last_sequence (last_sequence + 1 when
  // none was open; 0 in records stored before it was kept). A server that restarts loses
  // its open tracks; the robot sends the frames from here again, and the frames up to
  // last_sequence are perceived again to rebuild those tracks (SitePipeline, replayed).
  uint64_t replay_from = 0;
};

}  // namespace semap

#endif  // SEMAP_CORE_PIPELINE_SESSION_RECORD_H_
