#include "core/rgbd/rgbd_views.h"

#include <algorithm>

namespace semap {

std::vector<DescribedRgbdView> RgbdViewExtractor::Extract(const RgbdImage& image) const {
  const RgbdSegmenter::Result segmented = segmenter_.Segment(CloudFromImage(image, options_.cloud));
  const Eigen::Vector3f camera = CameraPosition(image.camera_pose);
  std::vector<DescribedRgbdView> views;
  for (const ColouredCloud& v : segmented.views) {
    DescribedRgbdView view;
    view.points = v.size();
    view.standing = segmenter_.StandingOf(segmented, v);
    const std::size_t step = std::max<std::size_t>(1, v.size() / options_.max_footprint_points);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector2d on_floor = v[i].position.head<2>().cast<double>();
      sum += on_floor;
      if (i % step == 0) view.footprint.push_back(on_floor);
    }
    view.centroid = sum / static_cast<double>(v.size());
    if (auto d = Surflet(v, camera, options_.surflet)) view.descriptors.push_back(std::move(*d));
    if (auto d = Tbgr(v, options_.tbgr)) view.descriptors.push_back(std::move(*d));
    if (auto d = ColourOpponent(v, options_.colour)) view.descriptors.push_back(std::move(*d));
    views.push_back(std::move(view));
  }
  return views;
}

}  // namespace semap
