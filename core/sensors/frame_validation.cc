#include "core/sensors/frame_validation.h"

#include <cmath>
#include <numbers>
#include <string>

#include "absl/strings/str_cat.h"

namespace semap {
namespace {

absl::Status Invalid(absl::string_view field, absl::string_view rule) {
  return absl::InvalidArgumentError(absl::StrCat(field, " ", rule));
}

std::string Describe(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return absl::StrCat(value);
}

absl::Status CheckFinite(absl::string_view field, double value) {
  if (!std::isfinite(value)) return Invalid(field, absl::StrCat("is ", Describe(value), "; it must be finite"));
  return absl::OkStatus();
}

absl::Status CheckPose(absl::string_view field, const Pose2& pose, double max_abs) {
  for (auto [name, value] : {std::pair{"x", pose.x}, {"y", pose.y}, {"theta", pose.theta}}) {
    const std::string full = absl::StrCat(field, ".", name);
    if (auto s = CheckFinite(full, value); !s.ok()) return s;
    if (std::abs(value) > max_abs) {
      return Invalid(full, absl::StrCat("is ", value, "; its magnitude must be at most ", max_abs));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckId(absl::string_view field, absl::string_view id, std::size_t max_length) {
  if (id.empty()) return Invalid(field, "is empty; it is required");
  if (id.size() > max_length) {
    return Invalid(field, absl::StrCat("has ", id.size(), " characters; at most ", max_length));
  }
  return absl::OkStatus();
}

absl::Status ValidateScan(const LaserScan& scan, const FrameLimits& limits) {
  const std::size_t n = scan.ranges.size();
  if (n == 0 || n > limits.max_beams) {
    return Invalid("scan.ranges",
                   absl::StrCat("has ", n, " values; a scan needs 1 to ", limits.max_beams));
  }
  if (auto s = CheckFinite("scan.angle_min", scan.angle_min); !s.ok()) return s;
  if (auto s = CheckFinite("scan.angle_increment", scan.angle_increment); !s.ok()) return s;
  if (scan.angle_increment == 0.0f) {
    return Invalid("scan.angle_increment", "is 0; beams must be apart");
  }
  const double span = std::abs(static_cast<double>(scan.angle_increment)) * (n - 1);
  if (span > 2.0 * std::numbers::pi + 1e-3) {
    return Invalid("scan.angle_increment",
                   absl::StrCat("times ", n - 1, " beam steps covers ", span,
                                " rad; a scan covers at most one turn (2 pi)"));
  }
  if (auto s = CheckFinite("scan.range_min", scan.range_min); !s.ok()) return s;
  if (auto s = CheckFinite("scan.range_max", scan.range_max); !s.ok()) return s;
  if (scan.range_min < 0.0f) {
    return Invalid("scan.range_min", absl::StrCat("is ", scan.range_min, "; it must be >= 0"));
  }
  if (!(scan.range_max > scan.range_min) || scan.range_max > limits.max_range_m) {
    return Invalid("scan.range_max",
                   absl::StrCat("is ", scan.range_max, "; it must be above range_min (",
                                scan.range_min, ") and at most ", limits.max_range_m));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const float r = scan.ranges[i];
    if (!std::isfinite(r) || r < 0.0f) {
      return Invalid(absl::StrCat("scan.ranges[", i, "]"),
                     absl::StrCat("is ", Describe(r),
                                  "; ranges must be finite and >= 0 (send range_max for no return)"));
    }
  }
  if (!scan.intensities.empty() && scan.intensities.size() != n) {
    return Invalid("scan.intensities", absl::StrCat("has ", scan.intensities.size(),
                                                    " values; it must be empty or match the ",
                                                    n, " ranges"));
  }
  return CheckPose("scan.sensor_pose", scan.sensor_pose, 100.0);
}

absl::Status ValidateRgbd(const RgbdImage& rgbd, const FrameLimits& limits) {
  for (auto [name, side] : {std::pair{"rgbd.width", rgbd.width}, {"rgbd.height", rgbd.height}}) {
    if (side == 0 || side > limits.max_image_side_px) {
      return Invalid(name, absl::StrCat("is ", side, "; it must be 1 to ", limits.max_image_side_px));
    }
  }
  const std::size_t pixels = static_cast<std::size_t>(rgbd.width) * rgbd.height;
  if (rgbd.depth_le16.size() != 2 * pixels) {
    return Invalid("rgbd.depth", absl::StrCat("has ", rgbd.depth_le16.size(), " bytes; width x height (",
                                              rgbd.width, " x ", rgbd.height, ") needs ",
                                              2 * pixels, " (uint16 per pixel)"));
  }
  if (rgbd.rgb.size() != 3 * pixels) {
    return Invalid("rgbd.color", absl::StrCat("has ", rgbd.rgb.size(), " bytes; width x height (",
                                              rgbd.width, " x ", rgbd.height, ") needs ",
                                              3 * pixels, " (RGB8 per pixel)"));
  }
  for (auto [name, f] : {std::pair{"rgbd.fx", rgbd.fx}, {"rgbd.fy", rgbd.fy}}) {
    if (!std::isfinite(f) || f <= 0.0) {
      return Invalid(name, absl::StrCat("is ", Describe(f), "; a focal length must be > 0"));
    }
  }
  if (auto s = CheckFinite("rgbd.cx", rgbd.cx); !s.ok()) return s;
  if (auto s = CheckFinite("rgbd.cy", rgbd.cy); !s.ok()) return s;
  const CameraPose& p = rgbd.camera_pose;
  for (auto [name, v] : {std::pair{"x", p.x}, {"y", p.y}, {"z", p.z}, {"qw", p.qw}, {"qx", p.qx},
                         {"qy", p.qy}, {"qz", p.qz}}) {
    if (auto s = CheckFinite(absl::StrCat("rgbd.camera_pose.", name), v); !s.ok()) return s;
  }
  const double norm = std::sqrt(p.qw * p.qw + p.qx * p.qx + p.qy * p.qy + p.qz * p.qz);
  if (std::abs(norm - 1.0) > 1e-3) {
    return Invalid("rgbd.camera_pose",
                   absl::StrCat("has a quaternion of norm ", norm, "; it must be a unit quaternion"));
  }
  return absl::OkStatus();
}

absl::Status ValidateMapPose(const RobotMapPose& map_pose, const FrameLimits& limits) {
  const Pose2& p = map_pose.map_from_robot;
  if (std::isnan(p.x) && std::isnan(p.y) && std::isnan(p.theta)) {
    return Invalid("map_pose.pose", "is missing (or all NaN); a map_pose needs the pose it gives");
  }
  if (auto s = CheckPose("map_pose.pose", p, limits.max_abs_coordinate_m); !s.ok()) return s;
  for (auto [name, sigma] : {std::pair{"map_pose.sigma_xy", map_pose.sigma_xy_m},
                             {"map_pose.sigma_theta", map_pose.sigma_theta_rad}}) {
    if (auto s = CheckFinite(name, sigma); !s.ok()) return s;
    if (sigma < 0.0) return Invalid(name, absl::StrCat("is ", sigma, "; a standard deviation must be >= 0"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateSiteId(absl::string_view site_id) {
  if (site_id.empty() || site_id.size() > 64) {
    return Invalid("site_id", absl::StrCat("has ", site_id.size(), " characters; it needs 1 to 64"));
  }
  for (char c : site_id) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
    if (!ok) {
      return Invalid("site_id", absl::StrCat("contains '", std::string(1, c),
                                             "'; only A-Z a-z 0-9 _ . - are allowed"));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateFrame(const SensorFrame& frame, const FrameLimits& limits) {
  if (auto s = ValidateSiteId(frame.site_id); !s.ok()) return s;
  if (auto s = CheckId("session_id", frame.session_id, limits.max_id_length); !s.ok()) return s;
  if (frame.robot_id.size() > limits.max_id_length) {
    return Invalid("robot_id", absl::StrCat("has ", frame.robot_id.size(), " characters; at most ",
                                            limits.max_id_length));
  }
  if (frame.sequence == 0) return Invalid("sequence", "is 0; sequence numbers start at 1");
  if (auto s = CheckFinite("timestamp", frame.timestamp); !s.ok()) return s;
  if (auto s = CheckPose("odometry", frame.odometry, limits.max_abs_coordinate_m); !s.ok()) return s;
  if (!frame.scan && !frame.rgbd && !frame.map_pose) {
    return Invalid("scan", "is missing; a frame without a laser scan needs rgbd or map_pose");
  }
  if (frame.scan) {
    if (auto s = ValidateScan(*frame.scan, limits); !s.ok()) return s;
  }
  if (frame.map_pose) {
    if (auto s = ValidateMapPose(*frame.map_pose, limits); !s.ok()) return s;
  }
  if (frame.rgbd) return ValidateRgbd(*frame.rgbd, limits);
  return absl::OkStatus();
}

}  // namespace semap
