#ifndef SEMAP_CORE_DESCRIPTION_POLYLINE_H_
#define SEMAP_CORE_DESCRIPTION_POLYLINE_H_

#include <vector>

#include <Eigen/Core>

namespace semap {

// Points at `spacing` along the polyline through `points` (in scan order), by linear
// interpolation between successive points: the first step of both laser descriptors, so
// that an object seen from afar, with few and sparse returns, yields about as many points
// as seen up close (thesis 4.3.1).
std::vector<Eigen::Vector2d> ResampleAlong(const std::vector<Eigen::Vector2d>& points, double spacing);

// The mean of each run of `window` consecutive points; the ends, where the window would
// overhang, are cut (thesis 4.3.2: "the borders are cut, which is acceptable because they
// are often noisy"). Fewer than `window` points give one mean of them all.
std::vector<Eigen::Vector2d> MovingAverage(const std::vector<Eigen::Vector2d>& points, int window);

// `count` points taken evenly along the sequence, first and last included.
std::vector<Eigen::Vector2d> EvenlySpaced(const std::vector<Eigen::Vector2d>& points, int count);

}  // namespace semap

#endif  // SEMAP_CORE_DESCRIPTION_POLYLINE_H_
