#include "core/mapping/distance_field.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace semap {
namespace {

// What a cell of a window recomputed (RecomputeAround: the grid read, the transform, the
// copy back) costs in cells of stencil laid (LowerAround: a comparison, a rare store).
// Measured with pipeline_bench's localised frames, 2-core EPYC: 5.6 to 8 ns against 0.66
// to 0.72 ns, 8 to 12 times. Either way the field is the same.
constexpr int64_t kStencilCellsPerWindowCell = 8;

// RecomputeAround transforms the changed cells grown by this many cells on each side:
// two margins (the cells that may change, and the occupied cells they may be nearest to)
// and a cell of rounding each.
int32_t WindowGrowth(int32_t margin) { return 2 * margin + 2; }

// A transform's distances in cells, to metres saturating at max_distance_m.
void ScaleToMetres(std::vector<float>& cells, double resolution_m, double max_distance_m) {
  const float saturated = static_cast<float>(max_distance_m), resolution = static_cast<float>(resolution_m);
  for (float& m : cells) m = std::min(saturated, m * resolution);
}

}  // namespace

bool DistanceField::Update(const OccupancyGrid& grid) {
  if (grid_ == &grid && version_ == grid.occupied_version()) return false;
  ++computations_;
  const std::optional<CellBounds> bounds = grid.ObservedBounds();
  // Everything is computed aside and swapped in at the end, so that a failed allocation
  // (std::bad_alloc) leaves the field as it was, sizes and values consistent.
  std::vector<float> metres;
  CellIndex min;
  int32_t width = 0, height = 0;
  const int32_t margin = MarginCells(grid);
  if (bounds) {
    // A margin of max distance around the observed area, so points just outside it get
    // their true distance rather than the saturation value.
    min = {bounds->min.x - margin, bounds->min.y - margin};
    width = bounds->width() + 2 * margin;
    height = bounds->height() + 2 * margin;
  }
  const bool same_extent = grid_ == &grid && bounds && min == min_ && width == width_ && height == height_;
  if (same_extent) {
    if (const std::optional<CellBounds> changed = grid.OccupancyChangesSince(version_)) {
      const std::optional<std::vector<CellIndex>> occupied = grid.OnlyNewlyOccupiedSince(version_);
      if (occupied && LowerAround(*occupied, *changed, margin)) {
        ++lowering_computations_;
      } else {
        RecomputeAround(grid, *changed, margin);
      }
      version_ = grid.occupied_version();
      ++window_computations_;
      return true;
    }
  }
  if (bounds) metres = Compute(grid, min, width, height);
  std::vector<double> likelihood;
  if (options_.likelihood_sigma_m > 0.0) {
    likelihood.resize(metres.size());
    FillLikelihoods(metres.data(), likelihood.data(), metres.size());
  }
  metres_.swap(metres);
  likelihood_.swap(likelihood);
  outside_likelihood_ = LikelihoodOf(options_.max_distance_m);
  min_ = min;
  width_ = width;
  height_ = height;
  resolution_ = grid.resolution();
  grid_ = &grid;
  version_ = grid.occupied_version();
  return true;
}

int32_t DistanceField::MarginCells(const OccupancyGrid& grid) const {
  return static_cast<int32_t>(std::ceil(options_.max_distance_m / grid.resolution()));
}

void DistanceField::RecomputeAround(const OccupancyGrid& grid, const CellBounds& changed, int32_t margin) {
  // Only cells within max distance of a changed cell can have a new distance, and only
  // occupied cells within max distance of those can be their nearest: the field is
  // recomputed over the changes grown by two margins and kept over them grown by one.
  // The exact transform gives each kept cell the value a whole recomputation would.
  auto grown = [&](int32_t by) {
    const CellIndex low{std::max(min_.x, changed.min.x - by), std::max(min_.y, changed.min.y - by)};
    const CellIndex high{std::min(min_.x + width_ - 1, changed.max.x + by),
                         std::min(min_.y + height_ - 1, changed.max.y + by)};
    return CellBounds{low, high};
  };
  const CellBounds kept = grown(margin + 1), window = grown(WindowGrowth(margin));
  if (kept.width() <= 0 || kept.height() <= 0) return;
  const std::vector<float> part = Compute(grid, window.min, window.width(), window.height());
  for (int32_t y = kept.min.y; y <= kept.max.y; ++y) {
    const float* from = &part[static_cast<std::size_t>(y - window.min.y) * window.width() + (kept.min.x - window.min.x)];
    float* to = &metres_[static_cast<std::size_t>(y - min_.y) * width_ + (kept.min.x - min_.x)];
    std::copy(from, from + kept.width(), to);
    if (likelihood_.empty()) continue;
    double* likely = &likelihood_[static_cast<std::size_t>(y - min_.y) * width_ + (kept.min.x - min_.x)];
    FillLikelihoods(from, likely, static_cast<std::size_t>(kept.width()));
  }
}

void DistanceField::MakeStencil(int32_t margin) {
  if (stencil_margin_ == margin && stencil_resolution_ == resolution_) return;
  const int32_t side = 2 * margin + 1;
  stencil_metres_.assign(static_cast<std::size_t>(side) * side, static_cast<float>(options_.max_distance_m));
  cv::Mat free(side, side, CV_8UC1, cv::Scalar(255));
  free.at<uint8_t>(margin, margin) = 0;
  cv::Mat cells(side, side, CV_32F, stencil_metres_.data());
  cv::distanceTransform(free, cells, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  ScaleToMetres(stencil_metres_, resolution_, options_.max_distance_m);
  stencil_likelihood_.clear();
  if (options_.likelihood_sigma_m > 0.0) {
    stencil_likelihood_.resize(stencil_metres_.size());
    FillLikelihoods(stencil_metres_.data(), stencil_likelihood_.data(), stencil_metres_.size());
  }
  stencil_margin_ = margin;
  stencil_resolution_ = resolution_;
}

bool DistanceField::LowerAround(const std::vector<CellIndex>& occupied, const CellBounds& changed, int32_t margin) {
  const int64_t side = 2 * margin + 1;
  const int32_t growth = 2 * WindowGrowth(margin);
  const int64_t window = static_cast<int64_t>(changed.width() + growth) * (changed.height() + growth);
  if (static_cast<int64_t>(occupied.size()) * side * side > kStencilCellsPerWindowCell * window) return false;
  MakeStencil(margin);
  for (const CellIndex& cell : occupied) {
    // The stencil's rows and columns that fall on the field.
    const int32_t x0 = std::max(cell.x - margin, min_.x), x1 = std::min(cell.x + margin, min_.x + width_ - 1);
    const int32_t y0 = std::max(cell.y - margin, min_.y), y1 = std::min(cell.y + margin, min_.y + height_ - 1);
    for (int32_t y = y0; y <= y1; ++y) {
      const std::size_t from = static_cast<std::size_t>(y - cell.y + margin) * side + (x0 - cell.x + margin);
      const std::size_t to = static_cast<std::size_t>(y - min_.y) * width_ + (x0 - min_.x);
      for (int32_t i = 0; i <= x1 - x0; ++i) {
        if (!(stencil_metres_[from + i] < metres_[to + i])) continue;
        metres_[to + i] = stencil_metres_[from + i];
        if (!likelihood_.empty()) likelihood_[to + i] = stencil_likelihood_[from + i];
      }
    }
  }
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
  grid.ForEachStoredCellIn({min, {min.x + width - 1, min.y + height - 1}}, [&](const CellIndex& cell, float log_odds) {
    if (!(log_odds > occupied_above)) return;  // NaN (unobserved) is not occupied
    free.at<uint8_t>(cell.y - min.y, cell.x - min.x) = 0;
    any_occupied = true;
  });
  if (!any_occupied) return metres;
  // Written straight into the field's memory (in cells), then scaled in place.
  cv::Mat cells(height, width, CV_32F, metres.data());
  cv::distanceTransform(free, cells, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  ScaleToMetres(metres, grid.resolution(), options_.max_distance_m);
  return metres;
}

double DistanceField::Distance(const Eigen::Vector2d& point) const {
  const std::size_t i = IndexOf(point);
  return i == kOutside ? options_.max_distance_m : metres_[i];
}

void DistanceField::FillLikelihoods(const float* metres, double* likelihood, std::size_t count) const {
  // Most of a building is further than max_distance_m from any wall: one exp for them all.
  const float saturated = static_cast<float>(options_.max_distance_m);
  const double at_saturation = LikelihoodOf(saturated);
  for (std::size_t i = 0; i < count; ++i) likelihood[i] = metres[i] == saturated ? at_saturation : LikelihoodOf(metres[i]);
}

double DistanceField::LikelihoodOf(double distance) const {
  // The very expression the localiser's score used per point, so the values are the same.
  const double inverse_two_sigma2 = 1.0 / (2.0 * options_.likelihood_sigma_m * options_.likelihood_sigma_m);
  return std::exp(-distance * distance * inverse_two_sigma2);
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
