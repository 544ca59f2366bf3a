#include "core/mapping/distance_field.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace semap {

bool DistanceField::Update(const OccupancyGrid& grid) {
  if (grid_ == &grid && version_ == grid.occupied_version()) return false;
  ++computations_;
  const std::optional<CellBounds> bounds = grid.ObservedBounds();
  // Everything is computed aside and swapped in at the end, so that a failed allocation
  // (std::bad_alloc) leaves the field as it was, sizes and values consistent.
  std::vector<float> metres;
  CellIndex min;
  int32_t width = 0, height = 0;
  if (bounds) {
    // A margin of max distance around the observed area, so points just outside it get
    // their true distance rather than the saturation value.
    const int32_t margin = static_cast<int32_t>(std::ceil(options_.max_distance_m / grid.resolution()));
    min = {bounds->min.x - margin, bounds->min.y - margin};
    width = bounds->width() + 2 * margin;
    height = bounds->height() + 2 * margin;
    metres = Compute(grid, min, width, height);
  }
  metres_.swap(metres);
  min_ = min;
  width_ = width;
  height_ = height;
  resolution_ = grid.resolution();
  grid_ = &grid;
  version_ = grid.occupied_version();
  return true;
}

std::vector<float> DistanceField::Compute(const OccupancyGrid& grid, const CellIndex& min, int32_t width,
                                          int32_t height) const {
  const float saturated = static_cast<float>(options_.max_distance_m);
  std::vector<float> metres(static_cast<std::size_t>(width) * height, saturated);
  // distanceTransform measures to the nearest zero pixel: occupied cells are the zeros.
  cv::Mat free(height, width, CV_8UC1, cv::Scalar(255));
  bool any_occupied = false;
  const float occupied_above = grid.occupied_log_odds();
  grid.ForEachStoredCell([&](const CellIndex& cell, float log_odds) {
    if (!(log_odds > occupied_above)) return;  // NaN (unobserved) is not occupied
    free.at<uint8_t>(cell.y - min.y, cell.x - min.x) = 0;
    any_occupied = true;
  });
  if (!any_occupied) return metres;
  // Written straight into the field's memory (in cells), then scaled in place.
  cv::Mat cells(height, width, CV_32F, metres.data());
  cv::distanceTransform(free, cells, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const float resolution = static_cast<float>(grid.resolution());
  for (float& m : metres) m = std::min(saturated, m * resolution);
  return metres;
}

double DistanceField::Distance(const Eigen::Vector2d& point) const {
  const int32_t x = static_cast<int32_t>(std::floor(point.x() / resolution_)) - min_.x;
  const int32_t y = static_cast<int32_t>(std::floor(point.y() / resolution_)) - min_.y;
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return options_.max_distance_m;
  return metres_[static_cast<std::size_t>(y) * width_ + x];
}

double DistanceField::Interpolated(const Eigen::Vector2d& point, Eigen::Vector2d* gradient) const {
  // Cell (i, j)'s value sits at its centre, (i + 0.5, j + 0.5) cells.
  const double gx = point.x() / resolution_ - 0.5 - min_.x, gy = point.y() / resolution_ - 0.5 - min_.y;
  const double fx0 = std::floor(gx), fy0 = std::floor(gy);
  const int32_t x0 = static_cast<int32_t>(fx0), y0 = static_cast<int32_t>(fy0);
  if (gradient) gradient->setZero();
  if (x0 < 0 || y0 < 0 || x0 + 1 >= width_ || y0 + 1 >= height_) return options_.max_distance_m;
  const double fx = gx - fx0, fy = gy - fy0;
  const std::size_t i = static_cast<std::size_t>(y0) * width_ + x0;
  const double v00 = metres_[i], v10 = metres_[i + 1], v01 = metres_[i + width_], v11 = metres_[i + width_ + 1];
  if (gradient) {
    *gradient = Eigen::Vector2d(((1 - fy) * (v10 - v00) + fy * (v11 - v01)) / resolution_,
                                ((1 - fx) * (v01 - v00) + fx * (v11 - v10)) / resolution_);
  }
  return (1 - fx) * (1 - fy) * v00 + fx * (1 - fy) * v10 + (1 - fx) * fy * v01 + fx * fy * v11;
}

}  // namespace semap
