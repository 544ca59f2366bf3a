#include "core/rgbd/people_split.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace semap {
namespace {

// The view's widest horizontal direction: the major axis of its points on the floor.
Eigen::Vector3f WidestHorizontal(const ColouredCloud& view, const Eigen::Vector3f& up) {
  const FloorAxes axes(up);
  Eigen::Vector2f mean = Eigen::Vector2f::Zero();
  for (const ColouredPoint& p : view) mean += axes.On(p.position);
  mean /= static_cast<float>(view.size());
  Eigen::Matrix2f covariance = Eigen::Matrix2f::Zero();
  for (const ColouredPoint& p : view) {
    const Eigen::Vector2f q = axes.On(p.position) - mean;
    covariance += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> solver(covariance);
  return axes.Direction(solver.eigenvectors().col(1));  // eigenvalues ascend: the major axis
}

// The bins at which to cut a height profile: between two heads, the middle of the lowest
// stretch when it lies min_dip below both.
std::vector<int> CutsBetweenHeads(const std::vector<double>& height, const PeopleSplitOptions& options) {
  const int window = std::max(1, static_cast<int>(std::lround(0.5 * options.min_head_separation_m / options.bin_m)));
  const int n = static_cast<int>(height.size());
  std::vector<int> heads;
  for (int i = 0; i < n; ++i) {
    if (height[i] < options.min_height_m) continue;
    bool highest = true;
    for (int j = std::max(0, i - window); j <= std::min(n - 1, i + window) && highest; ++j) highest = height[j] <= height[i];
    if (highest) heads.push_back(i);
  }
  std::vector<int> cuts;
  for (std::size_t k = 1; k < heads.size(); ++k) {
    const auto from = height.begin() + heads[k - 1], to = height.begin() + heads[k] + 1;
    const double lowest = *std::min_element(from, to);
    if (std::min(height[heads[k - 1]], height[heads[k]]) - lowest < options.min_dip_m) continue;
    // The middle of the lowest stretch: two people's shoulders are one level run.
    const auto first = std::find(from, to, lowest);
    const auto last = std::find(std::make_reverse_iterator(to), std::make_reverse_iterator(from), lowest);
    const int a = static_cast<int>(first - height.begin()), b = static_cast<int>(height.rend() - last) - 1;
    cuts.push_back((a + b) / 2);
  }
  return cuts;
}

}  // namespace

std::vector<ColouredCloud> SplitAtHeads(const ColouredCloud& view, const Eigen::Vector3f& up,
                                        const Eigen::Vector4f& floor, const PeopleSplitOptions& options) {
  if (view.empty()) return {view};
  const Eigen::Vector3f along = WidestHorizontal(view, up);
  float low = std::numeric_limits<float>::max(), high = std::numeric_limits<float>::lowest();
  for (const ColouredPoint& p : view) {
    low = std::min(low, along.dot(p.position));
    high = std::max(high, along.dot(p.position));
  }
  if (high - low < options.min_width_m) return {view};
  const int bins = static_cast<int>(std::ceil((high - low) / options.bin_m)) + 1;
  auto bin_of = [&](const ColouredPoint& p) {
    return std::clamp(static_cast<int>((along.dot(p.position) - low) / options.bin_m), 0, bins - 1);
  };
  std::vector<double> height(static_cast<std::size_t>(bins), 0.0);
  for (const ColouredPoint& p : view) {
    double& h = height[static_cast<std::size_t>(bin_of(p))];
    h = std::max(h, static_cast<double>(floor.head<3>().dot(p.position) + floor[3]));
  }
  const std::vector<int> cuts = CutsBetweenHeads(height, options);
  if (cuts.empty()) return {view};
  std::vector<ColouredCloud> parts(cuts.size() + 1);
  for (const ColouredPoint& p : view) {
    const auto part = std::upper_bound(cuts.begin(), cuts.end(), bin_of(p)) - cuts.begin();
    parts[static_cast<std::size_t>(part)].push_back(p);
  }
  std::erase_if(parts, [](const ColouredCloud& c) { return c.empty(); });
  return parts;
}

}  // namespace semap
