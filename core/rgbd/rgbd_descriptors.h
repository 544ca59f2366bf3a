#ifndef SEMAP_CORE_RGBD_RGBD_DESCRIPTORS_H_
#define SEMAP_CORE_RGBD_RGBD_DESCRIPTORS_H_

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/description/descriptor.h"
#include "core/rgbd/coloured_cloud.h"

namespace semap {

// The RGB-D view descriptors of thesis 3.3.2 and 5.4.1. Each is a histogram summing to 1.

// Surflet-pair relations (Wahl, Hillenbrand and Hirzinger 2003): for random pairs of the
// view's points with their normals (PCL's estimate, turned towards the camera), the
// three angles and the distance of the pair, each in `bins` bins: one bins^4 histogram.
// The distance is binned relative to the view's largest pair distance, so the descriptor
// is of shape alone (the laser's size descriptor carries the scale).
struct SurfletOptions {
  int bins = 5;                  // per feature: 5^4 = 625 values (the thesis author's code)
  int pairs = 10000;             // random pairs per view (the thesis author's code),
  std::size_t sample_points = 400;  // among this many random points, the only ones given normals
  double normal_radius_m = 0.05; // neighbourhood of a normal: two and a half voxels of the segmentation
  std::size_t min_points = 30;   // fewer: no descriptor
  uint64_t seed = 1;             // the pairs are drawn from a fixed seed: one view, one descriptor
};
std::optional<Descriptor> Surflet(const ColouredCloud& view, const Eigen::Vector3f& viewpoint,
                                  const SurfletOptions& options);

// TBGR, transformed blue-green-red (3.3.2): each channel normalised to zero mean and unit
// variance over the view, then `bins` bins over [-range, range] per channel (values
// beyond fall in the end bins). A global change of brightness or contrast leaves it as
// it was. A channel whose spread is below `min_spread` is divided by that instead: the
// spread of a plain surface is the camera's noise and 8-bit rounding, and dividing by it
// would make its histogram a picture of that noise.
struct TbgrOptions {
  int bins = 16;
  double range = 2.0;
  double min_spread = 6.0;  // of 255: twice a Kinect's colour noise
  std::size_t min_points = 30;
};
std::optional<Descriptor> Tbgr(const ColouredCloud& view, const TbgrOptions& options);

// Colour opponent (5.4.1): each point's colour in opponent space, O1 = R - G and
// O2 = R + G - 2B, over its intensity R + G + B (R, G, B in [0, 1]), in a bins x bins
// histogram over the space's extent (O1 in [-1, 1], O2 in [-2, 1]). Over the intensity:
// the unscaled O1 and O2 grow with the light, and a red cover's lit and shaded faces (the
// simulator's shading spans 0.44 to 1.2 of full light) fell bins apart, so that one
// object's views made different words from run to run. An intensity under
// `min_intensity` is divided by that instead: the hue of a near-black pixel is the
// camera's noise, so black counts as neutral, as grey and white do.
// 16 bins a side: with 8, a plain object's colour and all its shading fall in one bin,
// and two views are either equal or disjoint.
struct ColourOpponentOptions {
  int bins = 16;
  std::size_t min_points = 30;
  double min_intensity = 0.3;  // R + G + B; a tenth of full light in each channel
};
std::optional<Descriptor> ColourOpponent(const ColouredCloud& view, const ColourOpponentOptions& options);

}  // namespace semap

#endif  // SEMAP_CORE_RGBD_RGBD_DESCRIPTORS_H_
