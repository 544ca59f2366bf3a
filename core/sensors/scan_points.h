#ifndef SEMAP_CORE_SENSORS_SCAN_POINTS_H_
#define SEMAP_CORE_SENSORS_SCAN_POINTS_H_

#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// The map-frame endpoints of a scan's returns (beams without a return give none).
std::vector<Eigen::Vector2d> ScanEndpoints(const LaserScan& scan, const Pose2& map_from_robot);

}  // namespace semap

#endif  // SEMAP_CORE_SENSORS_SCAN_POINTS_H_
