#ifndef SEMAP_TESTS_SUPPORT_SIM_DETECTIONS_H_
#define SEMAP_TESTS_SUPPORT_SIM_DETECTIONS_H_

#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "core/mapping/distance_field.h"
#include "core/perception/novelty_detector.h"
#include "core/perception/tracker.h"
#include "robot-agent/sim/scenario.h"

namespace semap::testing {

// A simulated scan's endpoint in the map frame, with the truth id of what it hit.
struct Endpoint {
  Eigen::Vector2d point;
  int32_t id;
};

inline std::vector<Endpoint> Endpoints(const sim::SimFrame& f) {
  std::vector<Endpoint> points;
  const Pose2 map_from_sensor = f.truth.robot_pose * f.frame.scan->sensor_pose;
  for (std::size_t i = 0; i < f.frame.scan->ranges.size(); ++i) {
    const float r = f.frame.scan->ranges[i];
    if (!f.frame.scan->IsReturn(r)) continue;
    const double a = f.frame.scan->BeamAngle(i);
    points.push_back({map_from_sensor * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)), f.truth.beam_ids[i]});
  }
  return points;
}

// The ground-truth id most of a cluster's outliers came from: what triggered the
// detection (Algorithm 1 then adds nearby inliers, wall points among them, on purpose).
inline int32_t MajorityId(const PointCluster& c, const std::vector<Endpoint>& endpoints, const DistanceField& field) {
  std::map<int32_t, int> votes;
  for (const Eigen::Vector2d& p : c.points) {
    if (field.Distance(p) <= NoveltyDetector::Options{}.distance_threshold_m) continue;
    for (const Endpoint& e : endpoints) {
      if (e.point == p) {
        ++votes[e.id];
        break;
      }
    }
  }
  int32_t best = sim::kNoHit;
  int most = 0;
  for (const auto& [id, n] : votes) {
    if (n > most) best = id, most = n;
  }
  return best;
}

// The novelty detections of a simulated frame, each with the truth id it came from.
struct DetectionsWithTruth {
  std::vector<Detection> detections;
  std::vector<int32_t> truth;
};

inline DetectionsWithTruth DetectWithTruth(const NoveltyDetector& detector, const DistanceField& field,
                                           const sim::SimFrame& f) {
  const std::vector<Endpoint> endpoints = Endpoints(f);
  std::vector<Eigen::Vector2d> points;
  for (const Endpoint& e : endpoints) points.push_back(e.point);
  DetectionsWithTruth out;
  for (PointCluster& c : detector.Detect(field, points)) {
    out.truth.push_back(MajorityId(c, endpoints, field));
    out.detections.push_back({DetectionSource::kNovelty, c.points, c.centre});
  }
  return out;
}

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_SIM_DETECTIONS_H_
