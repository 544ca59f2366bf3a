#ifndef SEMAP_EVAL_RECOGNITION_DATASET_H_
#define SEMAP_EVAL_RECOGNITION_DATASET_H_

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/description/descriptor.h"
#include "robot-agent/sim/scenario.h"

namespace semap::eval {

// One laser view of the recorded object: its returns in scan order, in the robot's frame.
struct LaserView {
  std::vector<Eigen::Vector2d> points;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double odometer_m = 0.0;  // how far the robot had driven in this run when it saw this
};

// One camera view of the recorded object: the segmentation's view of it (thesis 3.3.2,
// the live service's own), described with surflet, TBGR and colour opponent.
struct CameraView {
  std::vector<Descriptor> descriptors;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // robot frame, on the floor
  double odometer_m = 0.0;
  std::size_t after_laser_views = 0;  // laser views recorded before it in its run
};

// One run of a spiral or approach-and-circle scenario: one object alone on the stage.
struct RecordedRun {
  std::string subject;  // the object's catalogue type: the label
  std::string session;
  std::vector<LaserView> views;
  std::vector<CameraView> camera_views;  // empty unless DatasetOptions::rgbd_rate_hz > 0
};

struct DatasetOptions {
  sim::ScenarioKind kind = sim::ScenarioKind::kSpiral;
  int runs_per_object = 0;              // 0: the scenario's default (2 spirals, 6 approaches)
  std::vector<std::string> object_types;  // empty: every movable type but the person
  double laser_rate_hz = 10.0;
  uint64_t seed = 1;
  // A view needs this many returns on the object: the novelty detector's size threshold
  // (Algorithm 1).
  std::size_t min_points = 5;
  // The camera (0: none). A camera view is the segmented view nearest the object, if
  // within `camera_match_m` of it: the stage holds nothing else.
  double rgbd_rate_hz = 0.0;
  static constexpr double kCameraRateHz = 2.0;  // --modalities all: as semap-server's --rgbd-rate
  uint32_t camera_width = 320;
  uint32_t camera_height = 240;
  double camera_match_m = 0.5;
};

// Runs the scenario and keeps, from each scan, the returns that hit the recorded object.
// The simulator's beam ids stand in for a converged novelty detector and tracker (issue
// 4 measured those at 95 % or more), so the experiments measure description and
// recognition alone. `progress` is called after each run with (done, total).
absl::StatusOr<std::vector<RecordedRun>> RecordRuns(const DatasetOptions& options,
                                                    const std::function<void(int, int)>& progress = {});

}  // namespace semap::eval

#endif  // SEMAP_EVAL_RECOGNITION_DATASET_H_
