#include "eval/recognition_dataset.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/rgbd/rgbd_views.h"

namespace semap::eval {
namespace {

// The segmented view nearest the subject (robot frame), if near enough.
std::optional<CameraView> CameraViewOf(const RgbdViewExtractor& extractor, const RgbdImage& image,
                                       const Eigen::Vector2d& subject_in_robot, double match_m) {
  std::optional<CameraView> best;
  double nearest = match_m;
  for (DescribedRgbdView& v : extractor.Extract(image)) {
    const double d = (v.centroid - subject_in_robot).norm();
    if (d >= nearest || v.descriptors.empty()) continue;
    nearest = d;
    best = CameraView{std::move(v.descriptors), v.centroid, 0.0, 0};
  }
  return best;
}

}  // namespace

absl::StatusOr<std::vector<RecordedRun>> RecordRuns(const DatasetOptions& options,
                                                    const std::function<void(int, int)>& progress) {
  sim::ScenarioOptions scenario;
  scenario.kind = options.kind;
  scenario.world = "lab";
  scenario.runs = options.runs_per_object;
  scenario.object_types = options.object_types;
  scenario.laser_rate_hz = options.laser_rate_hz;
  scenario.seed = options.seed;
  scenario.rgbd_rate_hz = options.rgbd_rate_hz;
  scenario.camera.width = options.camera_width;
  scenario.camera.height = options.camera_height;
  const RgbdViewExtractor extractor{RgbdViewExtractor::Options{}};
  absl::StatusOr<std::unique_ptr<sim::ScenarioRunner>> runner = sim::ScenarioRunner::Create(scenario);
  if (!runner.ok()) return runner.status();
  const std::vector<sim::RunPlan>& plans = (*runner)->runs();
  std::vector<RecordedRun> runs(plans.size());
  for (std::size_t r = 0; r < plans.size(); ++r) {
    runs[r].subject = plans[r].subject;
    runs[r].session = plans[r].session_id;
  }
  // The recorded object is the stage's only object; its id is the first placed object's.
  std::size_t run = 0;
  std::string session;
  Pose2 last_pose;
  double odometer = 0.0;
  while (std::optional<sim::SimFrame> f = (*runner)->Next()) {
    if (f->frame.session_id != session) {
      if (!session.empty()) {
        ++run;
        if (progress) progress(static_cast<int>(run), static_cast<int>(plans.size()));
      }
      session = f->frame.session_id;
      odometer = 0.0;
      last_pose = f->truth.robot_pose;
    }
    odometer += (f->truth.robot_pose.translation() - last_pose.translation()).norm();
    last_pose = f->truth.robot_pose;
    if (run >= plans.size() || plans[run].objects.empty() || !f->frame.scan || f->frame.scan->ranges.empty() ||
        f->truth.beam_ids.size() != f->frame.scan->ranges.size()) {
      continue;
    }
    const int32_t subject_id = plans[run].objects.front().id;
    if (f->frame.rgbd) {
      // Truth poses are in the map (dock) frame, the plan's in the world's.
      const auto subject = std::find_if(f->truth.objects.begin(), f->truth.objects.end(),
                                        [&](const sim::ObjectTruth& o) { return o.id == subject_id; });
      const Eigen::Vector2d at = subject == f->truth.objects.end() ? Eigen::Vector2d(1e9, 1e9)
                                                                   : Eigen::Vector2d(subject->pose.x, subject->pose.y);
      if (std::optional<CameraView> c =
              CameraViewOf(extractor, *f->frame.rgbd, f->truth.robot_pose.Inverse() * at, options.camera_match_m)) {
        c->odometer_m = odometer;
        c->after_laser_views = runs[run].views.size();
        runs[run].camera_views.push_back(std::move(*c));
      }
    }
    const LaserScan& scan = *f->frame.scan;
    LaserView view;
    view.odometer_m = odometer;
    for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
      if (f->truth.beam_ids[b] != subject_id || !scan.IsReturn(scan.ranges[b])) continue;
      const double a = scan.BeamAngle(b);
      view.points.push_back(scan.sensor_pose * Eigen::Vector2d(scan.ranges[b] * std::cos(a), scan.ranges[b] * std::sin(a)));
    }
    if (view.points.size() < options.min_points) continue;
    for (const Eigen::Vector2d& p : view.points) view.centroid += p;
    view.centroid /= static_cast<double>(view.points.size());
    runs[run].views.push_back(std::move(view));
  }
  if (progress) progress(static_cast<int>(plans.size()), static_cast<int>(plans.size()));
  return runs;
}

}  // namespace semap::eval
