#ifndef SEMAP_ROBOT_AGENT_SIM_SEGMENT_WORLD_H_
#define SEMAP_ROBOT_AGENT_SIM_SEGMENT_WORLD_H_

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/geometry/pose2.h"
#include "core/sensors/sensor_frame.h"

namespace semap::sim {

// A flat world of line segments (walls, box sides) that a simulated laser sees. Ray
// casting is exact: the nearest intersection of the beam with any segment.
class SegmentWorld {
 public:
  struct Segment {
    Eigen::Vector2d a;
    Eigen::Vector2d b;
  };

  void AddSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { segments_.push_back({a, b}); }
  // The outline of an axis-aligned rectangle.
  void AddRectangle(const Eigen::Vector2d& min, const Eigen::Vector2d& max);

  // Distance along the unit `direction` from `origin` to the first segment, or nothing
  // within max_range.
  std::optional<double> CastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                                double max_range) const;

  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
};

// A planar laser: its beam geometry, range limits and Gaussian range noise. The defaults
// are the Hokuyo UTM-30LX's (270 degrees in 0.25 degree steps, 0.1 to 30 m, 1 cm noise).
struct LaserModel {
  int beams = 1081;
  double angle_min = -2.356194490192345;        // -135 degrees
  double angle_increment = 0.004363323129985824;  // 0.25 degrees
  double range_min = 0.1;
  double range_max = 30.0;
  double noise_sigma_m = 0.01;      // to 10 m
  double far_noise_sigma_m = 0.03;  // beyond 10 m
  double height_m = 0.2;            // the scan plane above the floor
  Pose2 sensor_pose;                // robot_from_sensor
};

// A SICK LMS 2xx as on most older robots (and in the Radish logs): 180 degrees in 0.5
// degree steps, 361 beams, to 80 m, about 1 cm of noise.
LaserModel SickLmsLaser();
// "hokuyo" (the default LaserModel) or "sick"; INVALID_ARGUMENT naming both otherwise.
absl::StatusOr<LaserModel> LaserByName(const std::string& name);


}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_SEGMENT_WORLD_H_
