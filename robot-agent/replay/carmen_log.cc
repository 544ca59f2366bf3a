#include "robot-agent/replay/carmen_log.h"

#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include "absl/strings/string_view.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace semap::replay {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr float kFlaserRangeMax = 50.0f;
constexpr float kFlaserRangeMin = 0.01f;

// Reads whole lines from a gzip or plain file (zlib reads both).
class LineReader {
 public:
  explicit LineReader(const std::string& path) : file_(gzopen(path.c_str(), "rb")) {}
  ~LineReader() {
    if (file_) gzclose(file_);
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;
  bool ok() const { return file_ != nullptr; }
  bool Next(std::string& line) {
    line.clear();
    char buffer[1 << 16];
    while (gzgets(file_, buffer, sizeof(buffer))) {
      line += buffer;
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return true;
      }
    }
    return !line.empty();
  }
  std::string Error() {
    int code = 0;
    const char* message = gzerror(file_, &code);
    return code == Z_OK || code == Z_STREAM_END ? "" : message;
  }

 private:
  gzFile file_;
};

// A line split into tokens, read left to right.
class Tokens {
 public:
  explicit Tokens(const std::string& line) : parts_(absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty())) {}
  std::size_t remaining() const { return parts_.size() - next_; }
  absl::StatusOr<double> Number(const char* what) {
    if (next_ >= parts_.size()) return absl::InvalidArgumentError(absl::StrCat("line ends before ", what));
    const std::string token(parts_[next_++]);
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') {
      return absl::InvalidArgumentError(absl::StrCat(what, " is '", token, "', not a number"));
    }
    return value;
  }
  absl::StatusOr<std::size_t> Count(const char* what, std::size_t max) {
    absl::StatusOr<double> n = Number(what);
    if (!n.ok()) return n.status();
    if (*n < 0 || *n > static_cast<double>(max) || *n != std::floor(*n)) {
      return absl::InvalidArgumentError(absl::StrCat(what, " is ", *n, "; expected a count of 0 to ", max));
    }
    return static_cast<std::size_t>(*n);
  }
  void Skip(std::size_t n) { next_ += n; }

 private:
  std::vector<absl::string_view> parts_;
  std::size_t next_ = 1;  // token 0 is the message name
};

// Reads n ranges; every no-return value becomes range_max, readings below range_min stay
// (they are invalid readings and the server ignores them), negative ones become 0.
absl::Status ReadRanges(Tokens& t, std::size_t n, LaserScan& scan) {
  scan.ranges.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    absl::StatusOr<double> r = t.Number("a range");
    if (!r.ok()) return absl::InvalidArgumentError(absl::StrCat("range ", i, " of ", n, ": ", r.status().message()));
    double value = *r;
    if (!std::isfinite(value) || value >= scan.range_max) value = scan.range_max;
    if (value < 0) value = 0;
    scan.ranges[i] = static_cast<float>(value);
  }
  return absl::OkStatus();
}

absl::StatusOr<Pose2> ReadPose(Tokens& t, const char* what) {
  absl::StatusOr<double> x = t.Number(what), y = t.Number(what), theta = t.Number(what);
  if (!x.ok()) return x.status();
  if (!y.ok()) return y.status();
  if (!theta.ok()) return theta.status();
  return Pose2{*x, *y, *theta};
}

absl::Status ParseFlaser(Tokens& t, LogScan& out) {
  absl::StatusOr<std::size_t> n = t.Count("the beam count", 100000);
  if (!n.ok()) return n.status();
  if (*n < 2) return absl::InvalidArgumentError(absl::StrCat("a scan of ", *n, " beams"));
  if (t.remaining() < *n + 9) {
    return absl::InvalidArgumentError(absl::StrCat("expected ", *n, " ranges, 6 pose values and 3 trailing fields, got ",
                                                   t.remaining(), " fields"));
  }
  LaserScan& scan = out.scan;
  // 180 / 181 beams: 1 degree; 360 / 361: 0.5 degree; in general 180 degrees in n (even) or
  // n - 1 (odd) steps.
  const std::size_t steps = *n % 2 == 1 ? *n - 1 : *n;
  scan.angle_min = static_cast<float>(-90.0 * kDegree);
  scan.angle_increment = static_cast<float>(std::numbers::pi / steps);
  scan.range_min = kFlaserRangeMin;
  scan.range_max = kFlaserRangeMax;
  if (absl::Status s = ReadRanges(t, *n, scan); !s.ok()) return s;
  for (float& r : scan.ranges) {
    if (std::abs(r - 32.767f) < 0.0015f) r = kFlaserRangeMax;  // the 16-bit "no return"
  }
  absl::StatusOr<Pose2> pose = ReadPose(t, "the robot pose");
  if (!pose.ok()) return pose.status();
  out.robot_pose = *pose;
  t.Skip(3);  // odometry pose: the same as the robot pose in these logs
  absl::StatusOr<double> stamp = t.Number("ipc_timestamp");
  if (!stamp.ok()) return stamp.status();
  out.timestamp = *stamp;
  return absl::OkStatus();
}

// The geometry shared by ROBOTLASER1 and RAWLASER1, up to and including the remissions.
absl::Status ParseLaserGeometry(Tokens& t, LaserScan& scan) {
  t.Skip(1);  // laser_type
  absl::StatusOr<double> start = t.Number("start_angle"), fov = t.Number("field_of_view"),
                         resolution = t.Number("angular_resolution"), max_range = t.Number("maximum_range");
  for (const auto* v : {&start, &fov, &resolution, &max_range}) {
    if (!v->ok()) return v->status();
  }
  if (!(*resolution > 0) || !(*max_range > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("angular_resolution ", *resolution, " and maximum_range ", *max_range,
                                                   " must be positive"));
  }
  t.Skip(2);  // accuracy, remission_mode
  absl::StatusOr<std::size_t> n = t.Count("the beam count", 100000);
  if (!n.ok()) return n.status();
  scan.angle_min = static_cast<float>(*start);
  scan.angle_increment = static_cast<float>(*resolution);
  scan.range_min = 0.0f;
  scan.range_max = static_cast<float>(*max_range);
  if (absl::Status s = ReadRanges(t, *n, scan); !s.ok()) return s;
  absl::StatusOr<std::size_t> remissions = t.Count("the remission count", 100000);
  if (!remissions.ok()) return remissions.status();
  if (t.remaining() < *remissions) return absl::InvalidArgumentError("line ends inside the remissions");
  t.Skip(*remissions);
  return absl::OkStatus();
}

absl::Status ParseRobotLaser(Tokens& t, LogScan& out) {
  if (absl::Status s = ParseLaserGeometry(t, out.scan); !s.ok()) return s;
  absl::StatusOr<Pose2> laser = ReadPose(t, "the laser pose");
  if (!laser.ok()) return laser.status();
  absl::StatusOr<Pose2> robot = ReadPose(t, "the robot pose");
  if (!robot.ok()) return robot.status();
  out.robot_pose = *robot;
  out.scan.sensor_pose = robot->Inverse() * *laser;
  t.Skip(5);  // tv rv forward_safety_dist side_safety_dist turn_axis
  absl::StatusOr<double> stamp = t.Number("ipc_timestamp");
  if (!stamp.ok()) return stamp.status();
  out.timestamp = *stamp;
  return absl::OkStatus();
}

absl::Status ParseRawLaser(Tokens& t, LogScan& out, const Pose2& last_odometry) {
  if (absl::Status s = ParseLaserGeometry(t, out.scan); !s.ok()) return s;
  out.robot_pose = last_odometry;
  absl::StatusOr<double> stamp = t.Number("ipc_timestamp");
  if (!stamp.ok()) return stamp.status();
  out.timestamp = *stamp;
  return absl::OkStatus();
}

}  // namespace

absl::Status ParseCarmenLine(const std::string& line, std::size_t number, Pose2& last_odometry, CarmenLog& log) {
  const std::size_t first = line.find_first_not_of(" \t");
  if (first == std::string::npos || line[first] == '#') {
    ++log.other_lines;
    return absl::OkStatus();
  }
  const std::string name = line.substr(first, line.find_first_of(" \t", first) - first);
  Tokens tokens(line);
  LogScan scan;
  scan.message = name;
  scan.line = number;
  absl::Status parsed;
  if (name == "FLASER") {
    parsed = ParseFlaser(tokens, scan);
    ++log.flaser;
  } else if (name == "ROBOTLASER1") {
    parsed = ParseRobotLaser(tokens, scan);
    ++log.robotlaser;
  } else if (name == "RAWLASER1") {
    parsed = ParseRawLaser(tokens, scan, last_odometry);
    ++log.rawlaser;
  } else if (name == "ODOM") {
    ++log.odom;
    absl::StatusOr<Pose2> pose = ReadPose(tokens, "the odometry pose");
    if (!pose.ok()) return absl::InvalidArgumentError(absl::StrCat(log.path, ":", number, ": ODOM: ", pose.status().message()));
    last_odometry = *pose;
    return absl::OkStatus();
  } else {
    ++log.other_lines;
    return absl::OkStatus();
  }
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(log.path, ":", number, ": ", name, ": ", parsed.message()));
  }
  log.scans.push_back(std::move(scan));
  return absl::OkStatus();
}

absl::StatusOr<CarmenLog> ReadCarmenLog(const std::string& path) {
  LineReader reader(path);
  if (!reader.ok()) return absl::NotFoundError(absl::StrCat("cannot open log ", path));
  CarmenLog log;
  log.path = path;
  Pose2 last_odometry;
  std::string line;
  for (std::size_t number = 1; reader.Next(line); ++number) {
    if (absl::Status s = ParseCarmenLine(line, number, last_odometry, log); !s.ok()) return s;
  }
  if (const std::string error = reader.Error(); !error.empty()) {
    return absl::DataLossError(absl::StrCat(path, ": ", error));
  }
  return log;
}

absl::StatusOr<CarmenLog> ParseCarmenText(absl::string_view text, const std::string& name) {
  CarmenLog log;
  log.path = name;
  Pose2 last_odometry;
  std::size_t number = 1;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (absl::Status s = ParseCarmenLine(std::string(line), number++, last_odometry, log); !s.ok()) return s;
  }
  return log;
}

}  // namespace semap::replay
