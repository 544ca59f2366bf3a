#include "robot-agent/sim/render.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"

namespace semap::sim {
namespace {

class Canvas {
 public:
  Canvas(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double ppm)
      : min_(min), ppm_(ppm),
        image_(static_cast<int>((max.y() - min.y()) * ppm) + 1, static_cast<int>((max.x() - min.x()) * ppm) + 1,
               CV_8UC3, cv::Scalar(255, 255, 255)) {}
  cv::Point At(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::lround((p.x() - min_.x()) * ppm_)),
            image_.rows - 1 - static_cast<int>(std::lround((p.y() - min_.y()) * ppm_))};
  }
  void Part(const sim::Part& part, const Pose2& pose, const cv::Scalar& fill) {
    if (part.kind == Part::Kind::kDisc) {
      cv::circle(image_, At(pose * part.centre), std::max(1, static_cast<int>(part.radius * ppm_)), fill, cv::FILLED,
                 cv::LINE_AA);
      return;
    }
    std::vector<cv::Point> points;
    for (const Eigen::Vector2d& v : part.polygon) points.push_back(At(pose * v));
    cv::fillPoly(image_, std::vector<std::vector<cv::Point>>{points}, fill, cv::LINE_AA);
  }
  cv::Mat& image() { return image_; }

 private:
  Eigen::Vector2d min_;
  double ppm_;
  cv::Mat image_;
};

cv::Scalar Bgr(const Rgb& c) { return {static_cast<double>(c.b), static_cast<double>(c.g), static_cast<double>(c.r)}; }

}  // namespace

absl::Status RenderScenario(const ScenarioRunner& runner, const SimFrame& frame, const std::string& png_path,
                            double pixels_per_metre) {
  const World& world = runner.world();
  Eigen::Vector2d min = Eigen::Vector2d::Constant(1e9), max = Eigen::Vector2d::Constant(-1e9);
  for (const SegmentWorld::Segment& s : world.walls.segments()) {
    min = min.cwiseMin(s.a).cwiseMin(s.b);
    max = max.cwiseMax(s.a).cwiseMax(s.b);
  }
  for (const RunPlan& plan : runner.runs()) {
    for (const TimedPose& p : plan.trajectory) {
      min = min.cwiseMin(p.pose.translation());
      max = max.cwiseMax(p.pose.translation());
    }
  }
  min -= Eigen::Vector2d::Constant(0.5);
  max += Eigen::Vector2d::Constant(0.5);
  Canvas canvas(min, max, pixels_per_metre);

  for (const Placed& f : world.furniture) {
    for (const Band& band : f.type->bands) {
      for (const Part& part : band.parts) canvas.Part(part, f.pose, cv::Scalar(200, 200, 200));
    }
  }
  const std::vector<Placed>& objects = runner.runs().empty() ? world.objects : runner.runs().front().objects;
  for (const Placed& o : objects) {
    // Top view: upper bands first, so the footprint at the floor stays visible on top.
    const std::vector<Band> bands = ShapeAt(*o.type, 0.0);
    for (auto band = bands.rbegin(); band != bands.rend(); ++band) {
      for (const Part& part : band->parts) canvas.Part(part, o.pose, Bgr(band->side_colour));
    }
    cv::putText(canvas.image(), o.type->name, canvas.At(o.pose.translation() + Eigen::Vector2d(0.25, 0.25)),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  const int wall_px = std::max(1, static_cast<int>(std::lround(world.wall_thickness * pixels_per_metre)));
  for (const SegmentWorld::Segment& s : world.wall_lines) {
    cv::line(canvas.image(), canvas.At(s.a), canvas.At(s.b), cv::Scalar(0, 0, 0), wall_px);
  }
  for (std::size_t r = 0; r < runner.runs().size(); ++r) {
    std::vector<cv::Point> line;
    for (const TimedPose& p : runner.runs()[r].trajectory) line.push_back(canvas.At(p.pose.translation()));
    const double shade = runner.runs().size() > 1 ? 120.0 * r / (runner.runs().size() - 1) : 0.0;
    cv::polylines(canvas.image(), std::vector<std::vector<cv::Point>>{line}, false, cv::Scalar(220, 90 + shade, shade), 1,
                  cv::LINE_AA);
  }
  // The frame's scan from its true pose (truth poses are in the dock frame).
  const Pose2 world_from_robot = world.dock * frame.truth.robot_pose;
  const LaserScan scan = frame.frame.scan.value_or(LaserScan{});  // a camera-only robot's has no beams
  const Pose2 world_from_sensor = world_from_robot * scan.sensor_pose;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!scan.IsReturn(r)) continue;
    const double a = scan.BeamAngle(i);
    const Eigen::Vector2d end = world_from_sensor * Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    cv::circle(canvas.image(), canvas.At(end), 1, cv::Scalar(0, 0, 230), cv::FILLED);
  }
  const Eigen::Vector2d nose = world_from_robot * Eigen::Vector2d(0.3, 0.0);
  cv::circle(canvas.image(), canvas.At(world_from_robot.translation()), 6, cv::Scalar(0, 140, 0), 2, cv::LINE_AA);
  cv::line(canvas.image(), canvas.At(world_from_robot.translation()), canvas.At(nose), cv::Scalar(0, 140, 0), 2,
           cv::LINE_AA);
  if (!cv::imwrite(png_path, canvas.image())) {
    return absl::PermissionDeniedError(absl::StrCat("cannot write ", png_path));
  }
  return absl::OkStatus();
}

}  // namespace semap::sim
