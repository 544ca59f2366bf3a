#include "core/description/laser_descriptors.h"

#include <algorithm>
#include <cmath>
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

std::optional<Descriptor> ComputeTld(const std::vector<Eigen::Vector2d>& points, const TldOptions& options) {
  const std::vector<Eigen::Vector2d> kept =
      EvenlySpaced(MovingAverage(ResampleAlong(points, options.upsample_m), options.smoothing_window), options.points);
  if (kept.size() < 3) return std::nullopt;
  std::vector<double> grid(options.angle_bins * options.norm_bins, 0.0);
  auto add = [&](int a, int r, double weight) {
    if (a < 0 || a >= options.angle_bins || r < 0 || r >= options.norm_bins) return;
    grid[r * options.angle_bins + a] += weight;
  };
  const auto n = kept.size();
  // Every triple i < j < k, left to right: the angle at the middle point and the length of
  // the side opposite it. The O(n^3) count is why the points were down-sampled.
  for (std::size_t j = 1; j + 1 < n; ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      const Eigen::Vector2d u = kept[i] - kept[j];
      const double u_norm = u.norm();
      for (std::size_t k = j + 1; k < n; ++k) {
        const Eigen::Vector2d v = kept[k] - kept[j];
        const double denominator = u_norm * v.norm();
        const double cosine = denominator > 0.0 ? std::clamp(u.dot(v) / denominator, -1.0, 1.0) : 1.0;
        const double angle = std::acos(cosine);
        const double opposite = (kept[k] - kept[i]).norm();
        const int a = HistogramBin(angle, 0.0, kPi, options.angle_bins);
        const int r = std::min(static_cast<int>(opposite / options.norm_bin_m), options.norm_bins - 1);
        if (!options.spread) {
          add(a, r, 1.0);
          continue;
        }
        for (int da = -1; da <= 1; ++da) {
          for (int dr = -1; dr <= 1; ++dr) add(a + da, r + dr, (da == 0 ? 2.0 : 1.0) * (dr == 0 ? 2.0 : 1.0));
        }
      }
    }
  }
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
