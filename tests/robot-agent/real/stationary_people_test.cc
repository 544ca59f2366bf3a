// The real leg-tracker log (../shared/data, section C): a still robot, people walking past.
// The pipeline should keep only the background in its static map and detect and track
// the people, one track per person passing (issue 4).

#include <algorithm>
#include <cmath>
#include <limits>
#include <iostream>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/memory/object_queries.h"
#include "core/perception/own_motion.h"
#include "core/pipeline/site_pipeline.h"
#include "robot-agent/replay/carmen_log.h"

namespace semap {
namespace {

// A person passing as the background tells it, independently of the pipeline: the
// endpoints of beams 0.3 m or more in front of their median range, clustered by 0.6 m
// (two legs make one person), and the clusters linked from scan to scan by 0.6 m.
struct ReferencePass {
  std::vector<std::pair<std::size_t, Eigen::Vector2d>> sightings;  // scan, centroid
};

std::vector<Eigen::Vector2d> ClusterCentroids(const std::vector<Eigen::Vector2d>& points, double gap, std::size_t min_points) {
  std::vector<int> label(points.size(), -1);
  std::vector<Eigen::Vector2d> centroids;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (label[seed] >= 0) continue;
    const int id = static_cast<int>(centroids.size());
    std::vector<std::size_t> members{seed}, frontier{seed};
    label[seed] = id;
    while (!frontier.empty()) {
      const std::size_t i = frontier.back();
      frontier.pop_back();
      for (std::size_t j = 0; j < points.size(); ++j) {
        if (label[j] < 0 && (points[i] - points[j]).norm() <= gap) {
          label[j] = id;
          members.push_back(j);
          frontier.push_back(j);
        }
      }
    }
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t m : members) sum += points[m];
    centroids.push_back(members.size() >= min_points ? Eigen::Vector2d(sum / members.size())
                                                     : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  }
  std::erase_if(centroids, [](const Eigen::Vector2d& c) { return std::isnan(c.x()); });
  return centroids;
}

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
  std::vector<std::vector<FrameDetection>> detections_by_scan(log->scans.size());
  std::vector<ReferencePass> passes;
  std::vector<std::size_t> live;  // indices into passes, seen within the last 5 scans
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
    std::vector<Eigen::Vector2d> foreground_points;
    for (std::size_t b = 0; b < beams; ++b) {
      if (!s.scan.IsReturn(s.scan.ranges[b]) || s.scan.ranges[b] >= background[b] - 0.3f) continue;
      ++foreground;
      const double a = s.scan.BeamAngle(b);
      foreground_points.push_back(s.robot_pose * Eigen::Vector2d(s.scan.ranges[b] * std::cos(a), s.scan.ranges[b] * std::sin(a)));
    }
    std::erase_if(live, [&](std::size_t p) { return k - passes[p].sightings.back().first > 5; });
    for (const Eigen::Vector2d& c : ClusterCentroids(foreground_points, 0.6, 5)) {
      auto nearest = std::min_element(live.begin(), live.end(), [&](std::size_t a, std::size_t b) {
        return (passes[a].sightings.back().second - c).norm() < (passes[b].sightings.back().second - c).norm();
      });
      if (nearest != live.end() && passes[*nearest].sightings.back().first < k &&
          (passes[*nearest].sightings.back().second - c).norm() <= 0.6) {
        passes[*nearest].sightings.push_back({k, c});
      } else {
        live.push_back(passes.size());
        passes.push_back({{{k, c}}});
      }
    }
    for (const FrameDetection& d : result->detections) ++views_per_track[d.track_id];
    detections_by_scan[k] = result->detections;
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
  // (b) One track per person passing: for each reference pass of 2 s or more after the
  // map's first 10 s, the detections nearest its sightings should mostly carry one id.
  int long_passes = 0, one_track_passes = 0;
  std::size_t sightings = 0, sightings_matched = 0;
  for (const ReferencePass& pass : passes) {
    if (pass.sightings.size() < 20 || pass.sightings.front().first < 100) continue;
    ++long_passes;
    std::map<uint64_t, int> ids;
    int matched = 0;
    for (const auto& [scan, centroid] : pass.sightings) {
      const FrameDetection* nearest = nullptr;
      for (const FrameDetection& d : detections_by_scan[scan]) {
        if ((d.detection.centroid - centroid).norm() <= 0.5 &&
            (!nearest || (d.detection.centroid - centroid).norm() < (nearest->detection.centroid - centroid).norm())) {
          nearest = &d;
        }
      }
      if (!nearest) continue;
      ++matched;
      ++ids[nearest->track_id];
    }
    sightings += pass.sightings.size();
    sightings_matched += matched;
    int dominant = 0;
    for (const auto& [id, n] : ids) dominant = std::max(dominant, n);
    one_track_passes += matched > 0 && dominant >= 0.8 * matched;
  }
  std::cout << "leg-tracker log: " << on_background << " of " << occupied << " occupied cells on the background; "
            << foreground_detected << " of " << foreground_scans << " scans with people have a detection; "
            << long_tracks << " tracks of 20+ views for " << foreground_episode_starts.size()
            << " stretches with people in view; " << one_track_passes << " of " << long_passes
            << " reference passes of 2 s or more followed by one track for 80 % of their matched scans (" << sightings_matched
            << " of their " << sightings << " sightings matched a detection)\n";
  EXPECT_GE(on_background, 0.98 * occupied);
  EXPECT_GE(foreground_detected, 0.9 * foreground_scans);
  ASSERT_GE(long_passes, 5) << "the reference found too few people to judge the tracker by";
  EXPECT_GE(sightings_matched, 0.9 * sightings);
  EXPECT_GE(one_track_passes, 0.9 * long_passes);
}

// What moves in the leg-tracker log is people. The surfaces cue (own_motion.h) alone,
// without the track's travel, should find the walks that wandered far, and find still
// what stood still; and what is learned of the people is no object to find.
TEST(StationaryRobotWithPeople, PeopleWalkingPastMoveOnTheirOwnAndMakeNoObjectsToFind) {
  constexpr double kStoodWithinM = 0.5;  // a track whose views wandered less stood still
  absl::StatusOr<replay::CarmenLog> log =
      replay::ReadCarmenLog(std::string(SEMAP_DATA_DIR) + "/demo_stationary_simple_environment.carmen.log");
  ASSERT_TRUE(log.ok()) << log.status();
  SitePipeline pipeline("still", SitePipeline::Options{});
  std::vector<Track> ended;
  double now = 0.0;
  for (std::size_t k = 0; k < log->scans.size(); ++k) {
    SensorFrame frame;
    frame.site_id = "still";
    frame.session_id = "leg-tracker";
    frame.sequence = k + 1;
    frame.timestamp = log->scans[k].timestamp;
    frame.odometry = log->scans[k].robot_pose;
    frame.scan = log->scans[k].scan;
    now = frame.timestamp;
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(frame, now);
    ASSERT_TRUE(result.ok()) << result.status();
    for (Track& t : result->tracks_ended) ended.push_back(std::move(t));
  }
  for (Track& t : pipeline.EndSessionTracks("leg-tracker", now).tracks_ended) ended.push_back(std::move(t));
  DistanceField field{DistanceField::Options{}};
  field.Update(pipeline.grid());
  const OwnMotionOptions options;
  int walks = 0, walks_found = 0, stood = 0, stood_still = 0;
  for (const Track& t : ended) {
    if (t.views.size() < 20) continue;  // seen for 2 s or more
    const std::optional<double> still = StillShare(t, field, options);
    if (TrackTravel(t) > options.travel_m) {
      ++walks;
      walks_found += still && *still < options.max_still_share;
    } else if (TrackTravel(t) < kStoodWithinM) {
      ++stood;
      stood_still += still && *still > 1 - options.max_still_share;
    }
  }
  ObjectFilter every;
  every.include_moving = true;
  const std::size_t learned = ListObjects(pipeline.objects(), every, 0, 10000).objects.size();
  const std::size_t listed = ListObjects(pipeline.objects(), ObjectFilter{}, 0, 10000).objects.size();
  std::cout << "leg-tracker log: the surfaces cue finds " << walks_found << " of " << walks
            << " walks of 1.5 m or more, and " << stood_still << " of " << stood << " tracks that stood still; "
            << listed << " of " << learned << " objects learned are listed\n";
  ASSERT_GE(walks, 5);
  EXPECT_GE(walks_found, 0.8 * walks);
  EXPECT_EQ(stood_still, stood) << "standing still is not moving, whoever stands";
  EXPECT_LE(listed, 0.3 * learned);
}

}  // namespace
}  // namespace semap
