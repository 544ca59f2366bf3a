#ifndef SEMAP_CORE_SENSORS_BEAM_DIRECTIONS_H_
#define SEMAP_CORE_SENSORS_BEAM_DIRECTIONS_H_

#include <vector>

#include "core/sensors/sensor_frame.h"

namespace semap {

// The cosine and sine of each beam's angle (LaserScan::BeamAngle) of a scan. A robot's
// scans all share one geometry, and every step that places beams (the endpoints, the
// map's ray casting, segmentation) needs them: they are computed once per geometry and
// thread (the last few geometries are kept), the same values std::cos and std::sin give.
struct BeamDirections {
  std::vector<double> cos;
  std::vector<double> sin;
};

// Valid until the calling thread asks for more geometries than it keeps.
const BeamDirections& DirectionsOf(const LaserScan& scan);

}  // namespace semap

#endif  // SEMAP_CORE_SENSORS_BEAM_DIRECTIONS_H_
