#include "core/description/polyline.h"

#include <cmath>

namespace semap {

std::vector<Eigen::Vector2d> ResampleAlong(const std::vector<Eigen::Vector2d>& points, double spacing) {
  std::vector<Eigen::Vector2d> out;
  if (points.empty() || spacing <= 0.0) return out;
  out.push_back(points.front());
  double carried = 0.0;  // distance along the polyline since the last emitted point
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d from = points[i - 1];
    const Eigen::Vector2d step = points[i] - from;
    const double length = step.norm();
    if (length <= 0.0) continue;
    double at = spacing - carried;  // distance along this segment of the next point
    while (at <= length) {
      out.push_back(from + step * (at / length));
      at += spacing;
    }
    carried = length - (at - spacing);
  }
  return out;
}

std::vector<Eigen::Vector2d> MovingAverage(const std::vector<Eigen::Vector2d>& points, int window) {
  std::vector<Eigen::Vector2d> out;
  if (points.empty()) return out;
  const auto n = static_cast<int>(points.size());
  if (window <= 1) return points;
  if (n <= window) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : points) sum += p;
    out.push_back(sum / n);
    return out;
  }
  out.reserve(n - window + 1);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < window; ++i) sum += points[i];
  out.push_back(sum / window);
  for (int i = window; i < n; ++i) {
    sum += points[i] - points[i - window];
    out.push_back(sum / window);
  }
  return out;
}

std::vector<Eigen::Vector2d> EvenlySpaced(const std::vector<Eigen::Vector2d>& points, int count) {
  if (count <= 0 || points.empty()) return {};
  if (static_cast<int>(points.size()) <= count) return points;
  std::vector<Eigen::Vector2d> out;
  out.reserve(count);
  const double last = static_cast<double>(points.size() - 1);
  for (int k = 0; k < count; ++k) {
    const double at = count == 1 ? 0.0 : last * k / (count - 1);
    out.push_back(points[static_cast<std::size_t>(std::lround(at))]);
  }
  return out;
}

}  // namespace semap
