#ifndef SEMAP_CORE_MAPPING_DISTANCE_FIELD_H_
#define SEMAP_CORE_MAPPING_DISTANCE_FIELD_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/mapping/occupancy_grid.h"

namespace semap {

// Distance from any point to the nearest occupied cell of a grid (OpenCV's exact
// Euclidean distance transform), for the novelty detector (thesis Algorithm 1, line 3) and
// the localiser's likelihood field (thesis 3.4.2). It is recomputed only when the set of
// occupied cells has changed since the last update, and then only around the cells that
// changed while the mapped area keeps its extent.
class DistanceField {
 public:
  struct Options {
    double max_distance_m = 3.0;  // distances saturate here, and outside the grid
    // > 0: the field also keeps each cell's likelihood exp(-d^2 / (2 sigma^2)) for this
    // sigma (the localiser's likelihood field, Thrun, Burgard and Fox 6.4), looked up
    // rather than computed for every point of every pose the localiser tries.
    double likelihood_sigma_m = 0.0;
  };

  explicit DistanceField(const Options& options) : options_(options) {}

  // Brings the field up to date with the grid; returns whether it recomputed.
  bool Update(const OccupancyGrid& grid);

  // Metres to the nearest occupied cell's centre; max_distance_m beyond the mapped area or
  // when nothing is occupied.
  double Distance(const Eigen::Vector2d& point) const;

  // exp(-Distance(point)^2 / (2 sigma^2)) for options.likelihood_sigma_m, exactly as
  // computed from the distance; only when that sigma is > 0.
  double Likelihood(const Eigen::Vector2d& point) const {
    const std::size_t i = IndexOf(point);
    return i == kOutside ? outside_likelihood_ : likelihood_[i];
  }
  double likelihood_sigma_m() const { return options_.likelihood_sigma_m; }

  // The likelihood table seen in cell units, for a loop that looks up many points of one
  // pose (the localiser's score, most of a placement's time): the pose is scaled into
  // cells once, and each point then costs a multiply-add and a load rather than two
  // divisions and two floors. Valid until the next Update; only when that sigma is > 0.
  struct LikelihoodCells {
    const double* values = nullptr;
    int32_t width = 0, height = 0;
    double cells_per_metre = 0.0;
    CellIndex min;  // the first cell's index in the grid
    double outside = 0.0;
    // The likelihood at (x, y) in cells from the first cell's corner.
    double At(double x, double y) const {
      // Truncation is the floor only from 0 up, so (-1, 0) must be outside before the cast;
      // and comparing first keeps huge and NaN coordinates out of the int.
      if (!(x >= 0.0 && y >= 0.0 && x < width && y < height)) return outside;
      return values[static_cast<std::size_t>(static_cast<int32_t>(y)) * static_cast<std::size_t>(width) +
                    static_cast<std::size_t>(static_cast<int32_t>(x))];
    }
  };
  LikelihoodCells likelihood_cells() const {
    // Without a table, no cell is inside: every point reads `outside`, never a null table.
    const int32_t width = likelihood_.empty() ? 0 : width_, height = likelihood_.empty() ? 0 : height_;
    return {likelihood_.data(), width, height, 1.0 / resolution_, min_, outside_likelihood_};
  }

  // The distance interpolated bilinearly between cell centres, and its gradient (per
  // metre): smooth enough for a scan matcher to descend. Outside the field it is
  // max_distance_m with a zero gradient.
  double Interpolated(const Eigen::Vector2d& point, Eigen::Vector2d* gradient) const;

  uint64_t computations() const { return computations_; }
  // What the field and its likelihood table take in memory.
  std::size_t MemoryBytes() const {
    return metres_.capacity() * sizeof(float) + likelihood_.capacity() * sizeof(double);
  }
  // Of those, the ones that recomputed only around the changed cells...
  uint64_t window_computations() const { return window_computations_; }
  // ...and of those, the ones that only lowered distances around newly occupied cells.
  uint64_t lowering_computations() const { return lowering_computations_; }

 private:
  // The field over width x height cells from `min`, in metres.
  std::vector<float> Compute(const OccupancyGrid& grid, const CellIndex& min, int32_t width, int32_t height) const;
  static constexpr std::size_t kOutside = static_cast<std::size_t>(-1);
  // The index of the cell holding `point` in metres_, or kOutside.
  std::size_t IndexOf(const Eigen::Vector2d& point) const {
    const int32_t x = static_cast<int32_t>(std::floor(point.x() / resolution_)) - min_.x;
    const int32_t y = static_cast<int32_t>(std::floor(point.y() / resolution_)) - min_.y;
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return kOutside;
    return static_cast<std::size_t>(y) * width_ + x;
  }
  // The likelihood of a distance, for options.likelihood_sigma_m.
  double LikelihoodOf(double distance) const;
  // likelihood[i] = LikelihoodOf(metres[i]) for `count` cells.
  void FillLikelihoods(const float* metres, double* likelihood, std::size_t count) const;
  // Cells of margin around the observed area: max_distance_m.
  int32_t MarginCells(const OccupancyGrid& grid) const;
  // Brings the field up to date around the cells in `changed` (same extent as before).
  void RecomputeAround(const OccupancyGrid& grid, const CellBounds& changed, int32_t margin);
  // Brings it up to date when the only changes are `occupied`, cells that became occupied:
  // each cell's distance becomes the nearer of what it was and its distance to the new
  // cells, read off a stencil of one occupied cell's field (what the transform itself
  // gives), so that a handful of new cells costs a handful of stencils rather than a
  // transform over a window four margins wide. False, and nothing done, when the
  // stencils would cost more than that window: a batch of many new cells.
  bool LowerAround(const std::vector<CellIndex>& occupied, const CellBounds& changed, int32_t margin);
  // The field of one occupied cell at the centre of a (2 margin + 1)-cell square, in
  // metres and likelihoods, made on first use and again for another margin or resolution.
  void MakeStencil(int32_t margin);

  Options options_;
  std::vector<float> metres_;  // row-major, row 0 at min.y
  std::vector<double> likelihood_;  // the same cells; empty unless likelihood_sigma_m > 0
  double outside_likelihood_ = 0.0;
  CellIndex min_;
  int32_t width_ = 0, height_ = 0;
  double resolution_ = 0.05;
  uint64_t version_ = UINT64_MAX;
  const OccupancyGrid* grid_ = nullptr;
  uint64_t computations_ = 0;
  uint64_t window_computations_ = 0;
  uint64_t lowering_computations_ = 0;
  int32_t stencil_margin_ = -1;
  double stencil_resolution_ = 0.0;  // the stencil is in metres at this resolution
  std::vector<float> stencil_metres_;
  std::vector<double> stencil_likelihood_;
};

}  // namespace semap

#endif  // SEMAP_CORE_MAPPING_DISTANCE_FIELD_H_
