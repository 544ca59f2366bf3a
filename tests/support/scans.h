#ifndef SEMAP_TESTS_SUPPORT_SCANS_H_
#define SEMAP_TESTS_SUPPORT_SCANS_H_

#include "core/sensors/sensor_frame.h"

namespace semap::testing {

// A one-beam scan pointing along the sensor's x axis, for tests that need to know exactly
// which cells a beam crosses.
inline LaserScan OneBeam(float range, float range_max = 30.0f) {
  LaserScan scan;
  scan.angle_min = 0.0f;
  scan.angle_increment = 0.01f;
  scan.range_min = 0.1f;
  scan.range_max = range_max;
  scan.ranges = {range};
  return scan;
}

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_SCANS_H_
