#include "robot-agent/sim/trajectory.h"

#include <cmath>
#include <numbers>

namespace semap::sim {
namespace {

class Recorder {
 public:
  Recorder(const MotionLimits& limits, const Pose2& start) : limits_(limits), pose_(start) {
    poses_.push_back({0.0, start});
  }
  void TurnTo(double heading) {
    const double total = NormaliseAngle(heading - pose_.theta);
    const int steps = static_cast<int>(std::ceil(std::abs(total) / (limits_.turn_rate_rps / limits_.rate_hz)));
    const double start = pose_.theta;
    for (int k = 1; k <= steps; ++k) Emit({pose_.x, pose_.y, NormaliseAngle(start + total * k / steps)});
  }
  void DriveTo(const Eigen::Vector2d& target) {
    const Eigen::Vector2d from = pose_.translation();
    const double length = (target - from).norm();
    const int steps = static_cast<int>(std::ceil(length / (limits_.speed_mps / limits_.rate_hz)));
    for (int k = 1; k <= steps; ++k) {
      const Eigen::Vector2d p = from + (target - from) * (static_cast<double>(k) / steps);
      Emit({p.x(), p.y(), pose_.theta});
    }
  }
  // Follows a densely sampled curve at the robot's speed, heading along it.
  void Follow(const std::vector<Eigen::Vector2d>& curve) {
    const double step = limits_.speed_mps / limits_.rate_hz;
    double carried = 0.0;
    for (std::size_t i = 1; i < curve.size(); ++i) {
      const Eigen::Vector2d a = curve[i - 1], b = curve[i];
      const double length = (b - a).norm();
      const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
      double s = step - carried;
      for (; s <= length; s += step) {
        const Eigen::Vector2d p = a + (b - a) * (s / length);
        Emit({p.x(), p.y(), heading});
      }
      carried = length - (s - step);
    }
  }
  std::vector<TimedPose> Take() { return std::move(poses_); }
  const Pose2& pose() const { return pose_; }

 private:
  void Emit(const Pose2& p) {
    pose_ = p;
    poses_.push_back({poses_.size() / limits_.rate_hz, p});
  }
  const MotionLimits limits_;
  Pose2 pose_;
  std::vector<TimedPose> poses_;
};

}  // namespace

std::vector<TimedPose> FollowWaypoints(const Pose2& start, const std::vector<Eigen::Vector2d>& waypoints,
                                       const MotionLimits& limits) {
  Recorder recorder(limits, start);
  for (const Eigen::Vector2d& target : waypoints) {
    const Eigen::Vector2d d = target - recorder.pose().translation();
    if (d.norm() < 1e-6) continue;
    recorder.TurnTo(std::atan2(d.y(), d.x()));
    recorder.DriveTo(target);
  }
  return recorder.Take();
}

std::vector<TimedPose> Spiral(const Eigen::Vector2d& centre, double r_start, double r_end, double turns,
                              double start_angle, bool counter_clockwise, const MotionLimits& limits) {
  std::vector<Eigen::Vector2d> curve;
  const int samples = static_cast<int>(std::max(16.0, 400.0 * turns));
  const double sign = counter_clockwise ? 1.0 : -1.0;
  for (int k = 0; k <= samples; ++k) {
    const double f = static_cast<double>(k) / samples;
    const double angle = start_angle + sign * 2 * std::numbers::pi * turns * f;
    const double r = r_start + (r_end - r_start) * f;
    curve.push_back(centre + r * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  const Eigen::Vector2d d = curve[1] - curve[0];
  Recorder recorder(limits, {curve[0].x(), curve[0].y(), std::atan2(d.y(), d.x())});
  recorder.Follow(curve);
  return recorder.Take();
}

std::vector<TimedPose> ApproachAndCircle(const Eigen::Vector2d& centre, double bearing, double start_distance,
                                         double circle_radius, double arc, const MotionLimits& limits) {
  const Eigen::Vector2d out(std::cos(bearing), std::sin(bearing));
  const Eigen::Vector2d start = centre + start_distance * out;
  Recorder recorder(limits, {start.x(), start.y(), NormaliseAngle(bearing + std::numbers::pi)});
  recorder.DriveTo(centre + circle_radius * out);
  std::vector<Eigen::Vector2d> curve;
  const int samples = 200;
  for (int k = 0; k <= samples; ++k) {
    const double angle = bearing + arc * k / samples;
    curve.push_back(centre + circle_radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  const Eigen::Vector2d d = curve[1] - curve[0];
  recorder.TurnTo(std::atan2(d.y(), d.x()));
  recorder.Follow(curve);
  return recorder.Take();
}

Pose2 WalkerPose(const std::vector<Eigen::Vector2d>& path, double speed, double t) {
  if (path.empty()) return {};
  if (path.size() == 1) return {path[0].x(), path[0].y(), 0.0};
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  // Back and forth: distance along a there-and-back loop of twice the length.
  double s = std::fmod(speed * std::max(0.0, t), 2 * length);
  const bool returning = s > length;
  if (returning) s = 2 * length - s;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i - 1], b = path[i];
    const double l = (b - a).norm();
    if (s <= l || i + 1 == path.size()) {
      const Eigen::Vector2d p = a + (b - a) * (l > 0 ? std::min(1.0, s / l) : 0.0);
      const Eigen::Vector2d heading = returning ? a - b : b - a;
      return {p.x(), p.y(), std::atan2(heading.y(), heading.x())};
    }
    s -= l;
  }
  return {};
}

}  // namespace semap::sim
