// The real leg-tracker log (../shared/data, section C): a still robot, people walking past.
// The pipeline should keep only the background in its static map and detect and track
// the people.

#include <algorithm>
#include <iostream>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/pipeline/site_pipeline.h"
#include "robot-agent/replay/carmen_log.h"

namespace semap {
namespace {

TEST(StationaryRobotWithPeople, TheStaticMapHoldsTheBackgroundAndPeopleAreTracked) {
  absl::StatusOr<replay::CarmenLog> log =
      replay::ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/demo_stationary_simple_environment.carmen.log");
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ(log->scans.size(), 1265u);
  // The background of each beam: its median range over the log (people cross a beam a
  // small part of the time).
  const std::size_t beams = log->scans.front().scan.ranges.size();
  std::vector<float> background(beams);
  for (std::size_t b = 0; b < beams; ++b) {
    std::vector<float> r;
    for (const replay::LogScan& s : log->scans) r.push_back(s.scan.ranges[b]);
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    background[b] = r[r.size() / 2];
  }
  SitePipeline pipeline("still", SitePipeline::Options{});
  int foreground_scans = 0, foreground_detected = 0;
  std::map<uint64_t, int> views_per_track;
  std::vector<int> foreground_episode_starts;
  int last_foreground = -1000;
  for (std::size_t k = 0; k < log->scans.size(); ++k) {
    const replay::LogScan& s = log->scans[k];
    SensorFrame frame;
    frame.site_id = "still";
    frame.session_id = "leg-tracker";
    frame.sequence = k + 1;
    frame.timestamp = s.timestamp;
    frame.odometry = s.robot_pose;
    frame.scan = s.scan;
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(frame, 0.0);
    ASSERT_TRUE(result.ok()) << result.status();
    int foreground = 0;
    for (std::size_t b = 0; b < beams; ++b) {
      foreground += s.scan.IsReturn(s.scan.ranges[b]) && s.scan.ranges[b] < background[b] - 0.3f;
    }
    for (const FrameDetection& d : result->detections) ++views_per_track[d.track_id];
    if (foreground < 5 || k < 100) continue;  // the first 10 s build the map
    ++foreground_scans;
    foreground_detected += !result->detections.empty();
    if (static_cast<int>(k) - last_foreground > 20) foreground_episode_starts.push_back(static_cast<int>(k));
    last_foreground = static_cast<int>(k);
  }
  // (a) What the static map holds as occupied lies on the background.
  const OccupancyGrid& grid = pipeline.grid();
  std::set<std::pair<int32_t, int32_t>> background_cells;
  const replay::LogScan& any = log->scans.front();
  for (std::size_t b = 0; b < beams; ++b) {
    if (!any.scan.IsReturn(background[b])) continue;
    const double a = any.scan.BeamAngle(b);
    const CellIndex c = grid.CellOf(any.robot_pose * Eigen::Vector2d(background[b] * std::cos(a), background[b] * std::sin(a)));
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) background_cells.insert({c.x + dx, c.y + dy});
    }
  }
  int occupied = 0, on_background = 0;
  const std::optional<CellBounds> bounds = grid.ObservedBounds();
  ASSERT_TRUE(bounds.has_value());
  for (int32_t y = bounds->min.y; y <= bounds->max.y; ++y) {
    for (int32_t x = bounds->min.x; x <= bounds->max.x; ++x) {
      if (grid.State({x, y}) != CellState::kOccupied) continue;
      ++occupied;
      on_background += background_cells.contains({x, y});
    }
  }
  int long_tracks = 0;
  for (const auto& [id, views] : views_per_track) long_tracks += views >= 20;
  std::cout << "leg-tracker log: " << on_background << " of " << occupied << " occupied cells on the background; "
            << foreground_detected << " of " << foreground_scans << " scans with people have a detection; "
            << long_tracks << " tracks of 20+ views for " << foreground_episode_starts.size()
            << " stretches with people in view\n";
  EXPECT_GE(on_background, 0.98 * occupied);
  EXPECT_GE(foreground_detected, 0.9 * foreground_scans);
}

}  // namespace
}  // namespace semap
