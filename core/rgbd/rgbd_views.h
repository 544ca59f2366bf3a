#ifndef SEMAP_CORE_RGBD_RGBD_VIEWS_H_
#define SEMAP_CORE_RGBD_RGBD_VIEWS_H_

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/description/descriptor.h"
#include "core/rgbd/coloured_cloud.h"
#include "core/rgbd/rgbd_descriptors.h"
#include "core/rgbd/rgbd_segmenter.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// One object view of an RGB-D frame, ready for the tracker and the dictionaries: where it
// stands on the floor (robot frame), how high, on what, and its descriptors (surflet, TBGR, colour opponent:
// those the view had points enough for).
struct DescribedRgbdView {
  std::vector<Eigen::Vector2d> footprint;  // its points on the floor, robot frame, thinned
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  std::size_t points = 0;  // voxels of the view
  Standing standing;  // its heights above the floor, what holds it up
  std::vector<Descriptor> descriptors;
};

// The segmenter as the robot frame calls for: the camera's mount puts the floor at z = 0,
// known to a few centimetres, so a table filling the image is not taken for the floor.
inline RgbdSegmenter::Options RobotFrameSegmenterOptions() {
  RgbdSegmenter::Options options;
  options.floor_max_offset_m = 0.15;
  return options;
}

// An RGB-D frame to described views: segmentation (thesis 3.3.2) and the three RGB-D
// descriptors (5.4.1). Const and without shared state, so any thread may run it.
class RgbdViewExtractor {
 public:
  struct Options {
    CloudOptions cloud;
    RgbdSegmenter::Options segmenter = RobotFrameSegmenterOptions();
    SurfletOptions surflet;
    TbgrOptions tbgr;
    ColourOpponentOptions colour;
    std::size_t max_footprint_points = 200;  // the tracker compares point sets pairwise
  };
  explicit RgbdViewExtractor(const Options& options) : options_(options), segmenter_(options.segmenter) {}

  std::vector<DescribedRgbdView> Extract(const RgbdImage& image) const;

 private:
  Options options_;
  RgbdSegmenter segmenter_;
};

}  // namespace semap

#endif  // SEMAP_CORE_RGBD_RGBD_VIEWS_H_
