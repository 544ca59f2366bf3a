#ifndef SEMAP_CORE_PERCEPTION_SCAN_SEGMENTER_H_
#define SEMAP_CORE_PERCEPTION_SCAN_SEGMENTER_H_

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// A run of consecutive beams seen as one thing.
struct ScanSegment {
  std::size_t first_beam = 0;
  std::size_t last_beam = 0;  // inclusive
  std::vector<Eigen::Vector2d> points;  // map frame
};

// Laser segmentation, thesis 3.4.4: split the scan where consecutive points jump apart,
// drop small splits, drop the splits holding the scan's first or last beam (seen at the
// edge of the field of view), and drop splits occluded by a neighbouring split (one of
// their ends lies behind the neighbour's adjacent end, seen from the robot), keeping only
// plain views of objects.
class ScanSegmenter {
 public:
  struct Options {
    double jump_m = 0.5;             // a split between points further apart (gd_semnav: 0.5 m)
    std::size_t min_points = 10;     // smaller splits are noise (gd_semnav: 10 beams)
    // Splits whose chord is outside these bounds are not objects of interest: specks, or
    // walls (gd_semnav: 0.1 to 1 m; the thesis text gives none).
    double min_chord_m = 0.1;
    double max_chord_m = 1.0;
  };

  explicit ScanSegmenter(const Options& options) : options_(options) {}

  std::vector<ScanSegment> Segment(const LaserScan& scan, const Pose2& map_from_robot) const;

 private:
  Options options_;
};

}  // namespace semap

#endif  // SEMAP_CORE_PERCEPTION_SCAN_SEGMENTER_H_
