#ifndef SEMAP_CORE_MEMORY_VIEW_COVERAGE_H_
#define SEMAP_CORE_MEMORY_VIEW_COVERAGE_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace semap {

// From which sides a thing has been seen: the bearings from its footprint's middle to the
// robot at each view, in equal sectors of the circle, as a bit mask (bit k: bearings in
// [k, k + 1) * 360 / kViewSectors degrees of the map frame). A laser sees one side of a
// thing, the side facing it, so a model taken from a few sectors is one-sided: after a
// move and a turn the thing shows a side it does not hold (docs/results.md, issue 27).
inline constexpr int kViewSectors = 12;
using ViewSectors = uint32_t;
inline constexpr ViewSectors kAllViewSectors = (ViewSectors{1} << kViewSectors) - 1;

// The sector a bearing (radians, any value) falls in.
int SectorOf(double bearing);
// The middle of sector k (radians, in [0, 2 pi)).
double SectorMiddle(int sector);
// The sectors of the bearings from `centre` to each robot position; positions closer
// than `min_distance_m` say nothing of a side (the robot stands on it) and are skipped.
ViewSectors SectorsSeenFrom(const Eigen::Vector2d& centre, const std::vector<Eigen::Vector2d>& robot_positions,
                            double min_distance_m);
int SectorCount(ViewSectors sectors);
// The share of the circle seen, [0, 1].
double SeenShare(ViewSectors sectors);

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_VIEW_COVERAGE_H_
