#ifndef SEMAP_ROBOT_AGENT_REPLAY_CARMEN_LOG_H_
#define SEMAP_ROBOT_AGENT_REPLAY_CARMEN_LOG_H_

#include <cstddef>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/geometry/pose2.h"
#include "core/sensors/sensor_frame.h"

namespace semap::replay {

// One laser message of a CARMEN log, made into a scan of the v1 contract: beam angles
// made explicit, every "no return" reading set to range_max.
struct LogScan {
  std::string message;     // FLASER, ROBOTLASER1 or RAWLASER1
  std::size_t line = 0;    // 1-based line number in the file
  double timestamp = 0.0;  // ipc_timestamp as written (some logs have broken ones)
  // The robot pose the file gives with the scan: corrected in the *-corrected logs and
  // csail.log, raw odometry in mit-csail.clf; for RAWLASER1 the last ODOM pose before it
  // (the origin if there was none: a still robot).
  Pose2 robot_pose;
  LaserScan scan;
};

struct CarmenLog {
  std::string path;
  std::vector<LogScan> scans;
  std::size_t flaser = 0, robotlaser = 0, rawlaser = 0, odom = 0;
  std::size_t other_lines = 0;  // PARAM, NEFF, comments, messages semap does not use
};

// Reads a CARMEN text log, plain or gzip-compressed. A malformed line fails the whole read
// with INVALID_ARGUMENT naming the file, the line number and what is wrong.
//
// FLASER lines carry no geometry: by convention their n beams start at -90 degrees in 1
// degree steps (n = 180, 181) or 0.5 degree steps (n = 360, 361). Their no-return
// readings are the scanner's maximum (81.91, 50 and more, or 32.767 depending on the log);
// semap's range_max for them is 50 m and the 32.767 sentinel is mapped to it too.
absl::StatusOr<CarmenLog> ReadCarmenLog(const std::string& path);
// The same for a log already in memory (`name` stands for the file in errors).
absl::StatusOr<CarmenLog> ParseCarmenText(absl::string_view text, const std::string& name);
// One line of a log: a scan, an odometry pose (kept for the RAWLASER1 lines after it), or
// a line semap does not use; `number` is 1-based.
absl::Status ParseCarmenLine(const std::string& line, std::size_t number, Pose2& last_odometry, CarmenLog& log);

}  // namespace semap::replay

#endif  // SEMAP_ROBOT_AGENT_REPLAY_CARMEN_LOG_H_
