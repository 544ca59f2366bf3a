#include "core/description/laser_descriptors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/description/polyline.h"

namespace semap {
namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

std::optional<Descriptor> ComputePpld(const std::vector<Eigen::Vector2d>& points, const PpldOptions& options) {
  const std::vector<Eigen::Vector2d> p = ResampleAlong(points, options.resample_m);
  if (p.size() < 2) return std::nullopt;
  // Every ordered pair: the pair (i, j) and its reverse (j, i) share the length and differ
  // by pi in angle, so each unordered pair is measured once and counted both ways.
  struct Vector {
    float length, angle;
  };
  std::vector<Vector> vectors;
  vectors.reserve(p.size() * (p.size() - 1) / 2);
  std::vector<int> reference(options.reference_angle_bins, 0);
  const double reference_scale = options.reference_angle_bins / (2.0 * kPi);
  const int half = options.reference_angle_bins / 2;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const Eigen::Vector2d d = p[j] - p[i];
      const double angle = std::atan2(d.y(), d.x());
      vectors.push_back({static_cast<float>(d.norm()), static_cast<float>(angle)});
      // The reverse pair's angle is this one plus pi: half the histogram further on.
      const int b = std::min(static_cast<int>((angle + kPi) * reference_scale), options.reference_angle_bins - 1);
      ++reference[b];
      ++reference[(b + half) % options.reference_angle_bins];
    }
  }
  // The reference angle: the peak of the angle histogram (Rofer 2002), its bin's centre.
  const auto peak = std::max_element(reference.begin(), reference.end()) - reference.begin();
  const double reference_angle = -kPi + (static_cast<double>(peak) + 0.5) * 2.0 * kPi / options.reference_angle_bins;

  std::vector<float> histogram(options.distance_bins * options.angle_bins, 0.0f);
  const double angle_scale = options.angle_bins / (2.0 * kPi);
  const double distance_scale = options.distance_bins / options.max_distance_m;
  // Hot loop (tens of thousands of pairs per view): plain wrapping instead of remainder().
  auto add = [&](double length, double angle) {
    double relative = angle - reference_angle;
    if (relative < -kPi) relative += 2.0 * kPi;
    if (relative >= kPi) relative -= 2.0 * kPi;
    const int a = std::min(static_cast<int>((relative + kPi) * angle_scale), options.angle_bins - 1);
    const int r = std::min(static_cast<int>(length * distance_scale), options.distance_bins - 1);
    histogram[r * options.angle_bins + std::max(a, 0)] += 1.0f;
  };
  for (const Vector& v : vectors) {
    add(v.length, v.angle);
    add(v.length, v.angle > 0.0f ? v.angle - kPi : v.angle + kPi);
  }
  NormaliseToOne(histogram);
  return Descriptor{DescriptorType::kPpld, std::move(histogram)};
}

namespace {

// The bin of the angle at a triangle's middle point, from its cosine: an angle in [0, pi]
// lies at or beyond the b-th edge (b * pi / bins) exactly when its cosine is at most
// cos(b * pi / bins), so the bin is the count of edge cosines at or above it. Counting
// them one by one cost more than the acos it replaces; a table over [-1, 1] fine enough
// that a cell holds at most one edge gives the count with one comparison.
class AngleBinner {
 public:
  explicit AngleBinner(int angle_bins) {
    for (int b = 1; b < angle_bins; ++b) edges_.push_back(std::cos(b * kPi / angle_bins));
    for (int cells = kFirstCells; cells <= kMostCells; cells *= 2) {
      if (Tabulate(cells)) return;
    }
    table_.clear();  // edges too close for any table: count them
  }

  int Bin(double cosine) const {
    if (table_.empty()) return CountFrom(cosine, 0);
    const int cell = std::clamp(static_cast<int>((cosine + 1.0) * half_cells_), 0, static_cast<int>(table_.size()) - 1);
    const Cell& c = table_[cell];
    return c.above + (cosine <= c.edge_within);
  }

 private:
  struct Cell {
    int above = 0;  // edges above the cell: at or above any cosine in it
    double edge_within = -std::numeric_limits<double>::infinity();  // the one edge it may hold
  };
  static constexpr int kFirstCells = 256;
  static constexpr int kMostCells = 1 << 16;
  // A cosine's cell may be off by a rounding of its bounds: each cell is taken this much
  // wider on both sides, so that the edge a cosine must be compared with is never missed.
  static constexpr double kCellMargin = 1e-9;

  int CountFrom(double cosine, std::size_t first) const {
    int count = 0;
    for (std::size_t e = first; e < edges_.size(); ++e) count += cosine <= edges_[e];
    return count;
  }
  bool Tabulate(int cells) {
    table_.assign(cells, Cell{});
    half_cells_ = cells / 2.0;
    for (int i = 0; i < cells; ++i) {
      const double low = i / half_cells_ - 1.0 - kCellMargin, high = (i + 1) / half_cells_ - 1.0 + kCellMargin;
      int within = 0;
      for (double edge : edges_) {
        if (edge > high) {
          ++table_[i].above;
        } else if (edge >= low) {
          table_[i].edge_within = edge;
          ++within;
        }
      }
      if (within > 1) return false;
    }
    return true;
  }

  std::vector<double> edges_;  // descending
  std::vector<Cell> table_;
  double half_cells_ = 0.0;
};

// Spreads each triangle's count over its bin and the 8 around it with weights 1-2-1 in
// each direction, dropping what falls outside the grid: the same sums as spreading each
// triangle as it is counted, in nine passes over the grid instead of nine adds a triangle.
std::vector<double> SpreadCounts(const std::vector<int>& counts, int angle_bins, int norm_bins) {
  std::vector<double> spread(counts.size(), 0.0);
  for (int r = 0; r < norm_bins; ++r) {
    for (int a = 0; a < angle_bins; ++a) {
      const int count = counts[r * angle_bins + a];
      if (count == 0) continue;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int da = -1; da <= 1; ++da) {
          const int ta = a + da, tr = r + dr;
          if (ta < 0 || ta >= angle_bins || tr < 0 || tr >= norm_bins) continue;
          spread[tr * angle_bins + ta] += (da == 0 ? 2.0 : 1.0) * (dr == 0 ? 2.0 : 1.0) * count;
        }
      }
    }
  }
  return spread;
}

}  // namespace

std::optional<Descriptor> ComputeTld(const std::vector<Eigen::Vector2d>& points, const TldOptions& options) {
  const std::vector<Eigen::Vector2d> kept =
      EvenlySpaced(MovingAverage(ResampleAlong(points, options.upsample_m), options.smoothing_window), options.points);
  if (kept.size() < 3) return std::nullopt;
  const std::size_t n = kept.size();
  // Each pair's side length and its bin, computed once rather than once a triangle.
  std::vector<double> length(n * n);
  std::vector<int> norm_bin(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < n; ++k) {
      length[i * n + k] = (kept[k] - kept[i]).norm();
      norm_bin[i * n + k] = std::min(static_cast<int>(length[i * n + k] / options.norm_bin_m), options.norm_bins - 1);
    }
  }
  const AngleBinner angle_bin(options.angle_bins);
  std::vector<int> counts(options.angle_bins * options.norm_bins, 0);
  // Every triple i < j < k, left to right: the angle at the middle point and the length of
  // the side opposite it. The O(n^3) count is why the points were down-sampled. The sides
  // from j are laid out one coordinate to an array so that the innermost loop vectorises.
  std::vector<double> vx(n), vy(n);
  std::vector<int> cell(n);
  for (std::size_t j = 1; j + 1 < n; ++j) {
    for (std::size_t k = j + 1; k < n; ++k) {
      vx[k] = kept[k].x() - kept[j].x();
      vy[k] = kept[k].y() - kept[j].y();
    }
    const double* v_length = &length[j * n];
    for (std::size_t i = 0; i < j; ++i) {
      const double ux = kept[i].x() - kept[j].x(), uy = kept[i].y() - kept[j].y();
      const double u_length = v_length[i];
      const int* opposite_bin = &norm_bin[i * n];
      for (std::size_t k = j + 1; k < n; ++k) {
        const double denominator = u_length * v_length[k];
        const double cosine = denominator > 0.0 ? std::clamp((ux * vx[k] + uy * vy[k]) / denominator, -1.0, 1.0) : 1.0;
        cell[k] = opposite_bin[k] * options.angle_bins + angle_bin.Bin(cosine);
      }
      for (std::size_t k = j + 1; k < n; ++k) ++counts[cell[k]];
    }
  }
  std::vector<double> grid = options.spread ? SpreadCounts(counts, options.angle_bins, options.norm_bins)
                                            : std::vector<double>(counts.begin(), counts.end());
  std::vector<float> histogram(grid.begin(), grid.end());
  NormaliseToOne(histogram);
  return Descriptor{DescriptorType::kTld, std::move(histogram)};
}

std::optional<Descriptor> ComputeSize(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 2) return std::nullopt;
  double longest2 = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) longest2 = std::max(longest2, (points[j] - points[i]).squaredNorm());
  }
  return Descriptor{DescriptorType::kSize, {static_cast<float>(std::sqrt(longest2))}};
}

}  // namespace semap
