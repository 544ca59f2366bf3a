#ifndef SEMAP_CORE_DESCRIPTION_LASER_DESCRIPTORS_H_
#define SEMAP_CORE_DESCRIPTION_LASER_DESCRIPTORS_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/description/descriptor.h"

namespace semap {

// Descriptors of one laser view: the points of one segment, in scan order, in any frame
// (every descriptor here is invariant to rotation and translation).

// Pair-of-points laser descriptor, thesis 4.3.1 (defaults: 4.4.1).
struct PpldOptions {
  double resample_m = 0.003;
  int distance_bins = 6;           // over [0, max_distance_m]
  double max_distance_m = 1.0;     // longer pairs count in the last distance bin
  int angle_bins = 11;             // over [-pi, pi), relative to the reference angle
  int reference_angle_bins = 128;  // the histogram whose peak is the reference angle
};
std::optional<Descriptor> ComputePpld(const std::vector<Eigen::Vector2d>& points, const PpldOptions& options = {});

// Triangle laser descriptor, thesis 4.3.2 (defaults: 4.4.4).
struct TldOptions {
  double upsample_m = 0.001;
  int smoothing_window = 100;  // points averaged; the thesis's "2 * n neighbouring points"
  int points = 50;             // kept after smoothing, evenly spaced
  int angle_bins = 12;         // the angle at the middle point, over [0, pi]
  double norm_bin_m = 0.1;     // the side opposite it
  int norm_bins = 15;          // longer sides count in the last bin
  // Each triangle is spread over its bin and the 8 around it with weights 1-2-1 in each
  // direction (the thesis: "when a cell is hit, the neighbouring cells are incremented
  // too"), so that a value near a bin edge does not jump between bins.
  bool spread = true;
};
std::optional<Descriptor> ComputeTld(const std::vector<Eigen::Vector2d>& points, const TldOptions& options = {});

// The longest distance between two points of the view (thesis 5.4.1: about the perceived
// diameter of the object), one value in metres.
std::optional<Descriptor> ComputeSize(const std::vector<Eigen::Vector2d>& points);

}  // namespace semap

#endif  // SEMAP_CORE_DESCRIPTION_LASER_DESCRIPTORS_H_
