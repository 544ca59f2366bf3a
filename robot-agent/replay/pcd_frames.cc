#include "robot-agent/replay/pcd_frames.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <utility>

#include <Eigen/Geometry>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "core/rgbd/coloured_cloud.h"
#include "core/rgbd/rgbd_segmenter.h"

namespace semap::replay {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

// Least squares of pixel = focal * (coordinate / depth) + centre, one image axis.
struct AxisFit {
  double sum_a = 0, sum_aa = 0, sum_p = 0, sum_ap = 0, sum_pp = 0;
  std::size_t n = 0;
  void Add(double a, double pixel) {
    sum_a += a;
    sum_aa += a * a;
    sum_p += pixel;
    sum_ap += a * pixel;
    sum_pp += pixel * pixel;
    ++n;
  }
  // focal and centre; nullopt when the points do not spread over the axis.
  std::optional<std::pair<double, double>> Solve() const {
    const double det = n * sum_aa - sum_a * sum_a;
    if (n < 2 || !(std::abs(det) > 1e-12)) return std::nullopt;
    const double focal = (n * sum_ap - sum_a * sum_p) / det;
    return std::make_pair(focal, (sum_p - focal * sum_a) / n);
  }
};

// The pixels with depth: an organised cloud of a real camera has hundreds of thousands.
constexpr std::size_t kMinPixelsWithDepth = 100;

bool HasDepth(const ColouredPoint& p) { return std::isfinite(p.position.z()) && p.position.z() > 0.0f; }

uint16_t DepthMillimetres(float z) {
  const double mm = std::round(1000.0 * z);
  return mm >= 1.0 && mm <= 65535.0 ? static_cast<uint16_t>(mm) : 0;  // beyond 65.5 m: no depth
}

// Root-mean-square distance, in pixels, of the points from the pixels they sit at.
double ReprojectionRms(const OrganisedCloud& cloud, const RgbdImage& image) {
  double sum = 0;
  std::size_t n = 0;
  for (uint32_t v = 0; v < cloud.height; ++v) {
    for (uint32_t u = 0; u < cloud.width; ++u) {
      const ColouredPoint& point = cloud.points[static_cast<std::size_t>(v) * cloud.width + u];
      if (!HasDepth(point)) continue;
      const Eigen::Vector3f& p = point.position;
      const double du = image.fx * p.x() / p.z() + image.cx - u, dv = image.fy * p.y() / p.z() + image.cy - v;
      sum += du * du + dv * dv;
      ++n;
    }
  }
  return n ? std::sqrt(sum / n) : INFINITY;
}

// The rotation that turns camera axes into the robot's, for a robot whose up is `up` and
// whose forward is the camera's view levelled (both in the camera frame).
Eigen::Quaterniond RobotFromCamera(const Eigen::Vector3d& up) {
  const Eigen::Vector3d ahead = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d forward = (ahead - ahead.dot(up) * up).normalized();
  Eigen::Matrix3d camera_from_robot;
  camera_from_robot.col(0) = forward;
  camera_from_robot.col(1) = up.cross(forward);
  camera_from_robot.col(2) = up;
  return Eigen::Quaterniond(camera_from_robot.transpose()).normalized();
}

CameraPose PoseOf(const Eigen::Quaterniond& rotation, double height_m) {
  CameraPose mount;
  mount.z = height_m;
  mount.qw = rotation.w();
  mount.qx = rotation.x();
  mount.qy = rotation.y();
  mount.qz = rotation.z();
  return mount;
}

// The optical frame's up (-y) for a camera tilted down by `tilt`: turned towards it.
Eigen::Vector3d UpOfTiltedCamera(double tilt_rad) { return {0.0, -std::cos(tilt_rad), -std::sin(tilt_rad)}; }

// The bearings, seen from the robot, that the image's edges look along.
std::pair<double, double> FieldBearings(const RgbdImage& image) {
  const Eigen::Matrix3f rotation = CameraRotation(image.camera_pose);
  double low = INFINITY, high = -INFINITY;
  const double w = image.width - 1.0, h = image.height - 1.0;
  for (const auto& [u, v] : {std::pair{0.0, 0.0}, {w, 0.0}, {0.0, h}, {w, h}, {0.0, h / 2}, {w, h / 2}}) {
    const Eigen::Vector3f ray =
        rotation * Eigen::Vector3f(static_cast<float>((u - image.cx) / image.fx), static_cast<float>((v - image.cy) / image.fy), 1.0f);
    const double bearing = std::atan2(ray.y(), ray.x());
    low = std::min(low, bearing);
    high = std::max(high, bearing);
  }
  return {low, high};
}

}  // namespace

absl::StatusOr<std::vector<std::string>> ListPcdFrames(const std::string& directory, const PcdReplayOptions& options) {
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    return absl::NotFoundError(absl::StrCat(directory, ": no such directory"));
  }
  std::vector<std::string> files;
  std::size_t entries = 0;
  for (std::filesystem::directory_iterator it(directory, error), end; !error && it != end; it.increment(error)) {
    if (++entries > options.max_files) {
      return absl::InvalidArgumentError(
          absl::StrCat(directory, ": more than ", options.max_files, " entries; replay a smaller directory"));
    }
    if (it->path().extension() == ".pcd" && it->is_regular_file(error)) files.push_back(it->path().string());
  }
  if (error) return absl::InvalidArgumentError(absl::StrCat(directory, ": cannot be read: ", error.message()));
  if (files.empty()) return absl::InvalidArgumentError(absl::StrCat(directory, ": holds no .pcd file"));
  std::sort(files.begin(), files.end());
  return files;
}

std::optional<double> TimeFromFrameName(const std::string& path) {
  const std::string name = std::filesystem::path(path).stem().string();
  auto digits = [&](std::size_t from, std::size_t count) {
    return from + count <= name.size() &&
           std::all_of(name.begin() + from, name.begin() + from + count, [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  };
  for (std::size_t t = name.find('T', 8); t != std::string::npos; t = name.find('T', t + 1)) {
    if (!digits(t - 8, 8) || !digits(t + 1, 6)) continue;
    std::size_t end = t + 7;
    if (end < name.size() && name[end] == '.') {
      while (end + 1 < name.size() && std::isdigit(static_cast<unsigned char>(name[end + 1]))) ++end;
      ++end;
    }
    absl::Time time;
    std::string ignored;
    if (absl::ParseTime("%E4Y%m%dT%H%M%E*S", name.substr(t - 8, end - (t - 8)), absl::UTCTimeZone(), &time, &ignored)) {
      return absl::ToDoubleSeconds(time - absl::UnixEpoch());
    }
  }
  return std::nullopt;
}

absl::StatusOr<RgbdImage> ImageFromCloud(const OrganisedCloud& cloud, const PcdReplayOptions& options) {
  RgbdImage image;
  image.width = cloud.width;
  image.height = cloud.height;
  const std::size_t pixels = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.points.size() != pixels) {
    return absl::InvalidArgumentError(absl::StrCat("the cloud has ", cloud.points.size(), " points for ", cloud.width,
                                                   " x ", cloud.height, " pixels"));
  }
  image.depth_le16.assign(2 * pixels, 0);
  image.rgb.assign(3 * pixels, 0);
  AxisFit across, down;
  for (std::size_t i = 0; i < pixels; ++i) {
    const ColouredPoint& p = cloud.points[i];
    std::copy(p.rgb.begin(), p.rgb.end(), image.rgb.begin() + 3 * i);
    if (!HasDepth(p)) continue;
    image.SetDepthMm(i, DepthMillimetres(p.position.z()));
    across.Add(p.position.x() / p.position.z(), static_cast<double>(i % cloud.width));
    down.Add(p.position.y() / p.position.z(), static_cast<double>(i / cloud.width));
  }
  if (across.n < kMinPixelsWithDepth) {
    return absl::InvalidArgumentError(absl::StrCat(across.n, " of its ", pixels, " pixels have depth; at least ",
                                                   kMinPixelsWithDepth, " are needed to fit the camera"));
  }
  const auto fx = across.Solve(), fy = down.Solve();
  if (!fx || !fy || !(fx->first > 0) || !(fy->first > 0)) {
    return absl::InvalidArgumentError("its points do not fit a camera looking along +z over its pixel grid");
  }
  std::tie(image.fx, image.cx) = *fx;
  std::tie(image.fy, image.cy) = *fy;
  if (const double rms = ReprojectionRms(cloud, image); !(rms <= options.max_reprojection_px)) {
    return absl::InvalidArgumentError(absl::StrCat("its points lie ", rms, " pixels (root mean square) from a pinhole ",
                                                   "camera's; at most ", options.max_reprojection_px, " for a camera frame"));
  }
  return image;
}

absl::StatusOr<CameraPose> MountFromFloor(const RgbdImage& image) {
  RgbdImage in_camera = image;
  in_camera.camera_pose = CameraPose{};
  const ColouredCloud cloud = CloudFromImage(in_camera, CloudOptions{});
  RgbdSegmenter::Options options;
  options.floor_max_tilt_deg = 12.0;  // guesses 20 degrees apart, overlapping
  const RgbdSegmenter segmenter(options);
  std::optional<Eigen::Vector4f> best;
  std::size_t best_points = 0;
  for (double tilt_deg : {0.0, 20.0, 40.0, 60.0}) {
    const Eigen::Vector3f up = UpOfTiltedCamera(tilt_deg * kRadiansPerDegree).cast<float>();
    const RgbdSegmenter::Result found = segmenter.Segment(cloud, up);
    // n.p + d = 0 with n up: the camera, at the origin, stands d above the plane.
    if (found.floor && (*found.floor)[3] > 0.0f && found.floor_points > best_points) {
      best = found.floor;
      best_points = found.floor_points;
    }
  }
  if (!best) return absl::NotFoundError("no floor in view to find the camera's height and tilt from");
  return PoseOf(RobotFromCamera(best->head<3>().cast<double>().normalized()), (*best)[3]);
}

CameraPose MountAt(double height_m, double tilt_deg) {
  return PoseOf(RobotFromCamera(UpOfTiltedCamera(tilt_deg * kRadiansPerDegree)), height_m);
}

double TiltDegrees(const CameraPose& mount) {
  const Eigen::Vector3f ahead = CameraRotation(mount) * Eigen::Vector3f::UnitZ();
  return -std::asin(std::clamp(ahead.z(), -1.0f, 1.0f)) / kRadiansPerDegree;
}

LaserScan ScanFromImage(const RgbdImage& image, const PcdReplayOptions& options) {
  LaserScan scan;
  const auto [low, high] = FieldBearings(image);
  const double increment = options.scan_increment_deg * kRadiansPerDegree;
  const std::size_t beams = static_cast<std::size_t>(std::ceil((high - low) / increment)) + 1;
  scan.angle_min = static_cast<float>(low);
  scan.angle_increment = static_cast<float>(increment);
  scan.range_min = static_cast<float>(options.scan_range_min_m);
  scan.range_max = static_cast<float>(options.scan_range_max_m);
  scan.ranges.assign(beams, scan.range_max);
  scan.sensor_pose = Pose2{image.camera_pose.x, image.camera_pose.y, 0.0};
  std::vector<float> floor_reach(beams, 0.0f);
  CloudOptions cloud_options;
  cloud_options.max_depth_m = options.scan_range_max_m;
  for (const ColouredPoint& p : CloudFromImage(image, cloud_options)) {
    if (p.position.z() > options.scan_max_height_m) continue;
    const double dx = p.position.x() - scan.sensor_pose.x, dy = p.position.y() - scan.sensor_pose.y;
    const double beam = std::round((std::atan2(dy, dx) - low) / increment);
    if (beam < 0 || beam >= static_cast<double>(beams)) continue;
    const auto b = static_cast<std::size_t>(beam);
    const auto range = static_cast<float>(std::hypot(dx, dy));
    if (p.position.z() < options.scan_min_height_m) {
      floor_reach[b] = std::max(floor_reach[b], range);
    } else if (range >= scan.range_min) {
      scan.ranges[b] = std::min(scan.ranges[b], range);
    }
  }
  const auto seen_open = static_cast<float>(options.scan_range_max_m - options.scan_open_margin_m);
  for (std::size_t b = 0; b < beams; ++b) {
    if (scan.ranges[b] >= scan.range_max && floor_reach[b] < seen_open) scan.ranges[b] = 0.0f;
  }
  return scan;
}

PcdFrameReader::PcdFrameReader(std::vector<std::string> files, const PcdReplayOptions& options)
    : files_(std::move(files)), options_(options) {}

std::optional<absl::StatusOr<SensorFrame>> PcdFrameReader::Next() {
  if (files_.empty() || next_ >= size()) return std::nullopt;
  const std::string& path = files_[next_++ % files_.size()];
  return Read(path);
}

double PcdFrameReader::FrameTime(const std::string& path) {
  const std::optional<double> named = TimeFromFrameName(path);
  // Time never goes backwards in a stream: a name without a time, or out of order, takes
  // the interval after the frame before.
  const double time = named && *named > last_time_ ? *named
                      : last_time_ < 0          ? 0.0
                                                : last_time_ + options_.frame_interval_s;
  last_time_ = time;
  return time;
}

absl::StatusOr<SensorFrame> PcdFrameReader::Read(const std::string& path) {
  absl::StatusOr<OrganisedCloud> cloud = LoadOrganisedPcd(path, options_.max_points);
  if (!cloud.ok()) return cloud.status();  // it names the file
  absl::StatusOr<RgbdImage> image = ImageFromCloud(*cloud, options_);
  if (!image.ok()) return absl::InvalidArgumentError(absl::StrCat(path, ": ", image.status().message()));
  if (!options_.mount) {
    absl::StatusOr<CameraPose> mount = MountFromFloor(*image);
    if (!mount.ok()) {
      return absl::NotFoundError(absl::StrCat(path, ": ", mount.status().message(), "; give the camera's height and tilt"));
    }
    options_.mount = *mount;
  }
  image->camera_pose = *options_.mount;
  SensorFrame frame;
  frame.robot_id = "pcd";
  frame.sequence = next_;
  frame.timestamp = FrameTime(path);
  if (options_.with_scan) {
    frame.scan = ScanFromImage(*image, options_);
  } else {
    // Without a scan the service cannot place the frame itself: the robot says it stands
    // at the map's origin, as its odometry does.
    frame.map_pose = RobotMapPose{};
  }
  frame.rgbd = std::move(*image);
  return frame;
}

}  // namespace semap::replay
