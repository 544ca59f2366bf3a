#include "core/mapping/free_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace semap {
namespace {

constexpr float kUnreached = std::numeric_limits<float>::infinity();

}  // namespace

absl::StatusOr<FreeSpace> FreeSpace::Of(const OccupancyGrid& grid, const Options& options,
                                        const std::optional<Window>& window) {
  std::optional<CellBounds> bounds = grid.ObservedBounds();
  if (!bounds) return absl::FailedPreconditionError("the map has no observed cells yet: there is nowhere to drive");
  if (window) {
    const Eigen::Vector2d half(window->half_side_m, window->half_side_m);
    const CellIndex low = grid.CellOf(window->centre - half), high = grid.CellOf(window->centre + half);
    bounds->min = {std::max(bounds->min.x, low.x), std::max(bounds->min.y, low.y)};
    bounds->max = {std::min(bounds->max.x, high.x), std::min(bounds->max.y, high.y)};
    if (bounds->min.x > bounds->max.x || bounds->min.y > bounds->max.y) {
      return absl::FailedPreconditionError(absl::StrFormat("the map has no observed cells within %.1f m of (%.2f, %.2f)",
                                                           window->half_side_m, window->centre.x(), window->centre.y()));
    }
  }
  const auto cells = static_cast<std::size_t>(bounds->width()) * static_cast<std::size_t>(bounds->height());
  if (cells > options.max_cells) {
    return absl::FailedPreconditionError(absl::StrCat("the map spans ", cells, " cells; routes are planned over at most ",
                                                      options.max_cells));
  }
  return FreeSpace(grid, *bounds, options);
}

FreeSpace::FreeSpace(const OccupancyGrid& grid, CellBounds bounds, const Options& options)
    : resolution_(grid.resolution()),
      origin_(grid.CellCorner(bounds.min)),
      width_(bounds.width()),
      height_(bounds.height()),
      passable_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0) {
  // Occupied cells are gathered from a border of the clearance beyond the bounds too: a
  // wall just outside a window still closes the cells beside it inside.
  const int r = std::isfinite(options.clearance_m) && options.clearance_m > 0
                    ? static_cast<int>(std::ceil(options.clearance_m / resolution_))
                    : 0;
  std::vector<std::pair<int, int>> occupied;  // cell offsets from bounds.min
  for (int32_t y = -r; y < height_ + r; ++y) {
    for (int32_t x = -r; x < width_ + r; ++x) {
      const CellState state = grid.State({bounds.min.x + x, bounds.min.y + y});
      const bool inside = x >= 0 && y >= 0 && x < width_ && y < height_;
      if (inside && state == CellState::kFree) passable_[static_cast<std::size_t>(y) * width_ + x] = 1;
      if (state == CellState::kOccupied) occupied.emplace_back(x, y);
    }
  }
  // Every cell within the clearance of an occupied one is closed: a disc around each.
  for (const auto& [cx, cy] : occupied) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= width_ || y >= height_ || dx * dx + dy * dy > r * r) continue;
        passable_[static_cast<std::size_t>(y) * width_ + x] = 0;
      }
    }
  }
}

std::optional<std::size_t> FreeSpace::IndexOf(const Eigen::Vector2d& point) const {
  if (!point.allFinite()) return std::nullopt;
  const double fx = std::floor((point.x() - origin_.x()) / resolution_);
  const double fy = std::floor((point.y() - origin_.y()) / resolution_);
  if (fx < 0 || fy < 0 || fx >= width_ || fy >= height_) return std::nullopt;
  return static_cast<std::size_t>(fy) * width_ + static_cast<std::size_t>(fx);
}

Eigen::Vector2d FreeSpace::CentreOf(std::size_t index) const {
  return origin_ + resolution_ * Eigen::Vector2d(static_cast<double>(index % width_) + 0.5,
                                                 static_cast<double>(index / width_) + 0.5);
}

void FreeSpace::Close(const Eigen::Vector2d& centre, double radius_m) {
  ForCellsWithin(centre, radius_m, [&](std::size_t i) { passable_[i] = 0; });
}

bool FreeSpace::Passable(const Eigen::Vector2d& point) const {
  const std::optional<std::size_t> i = IndexOf(point);
  return i && passable_[*i] != 0;
}

bool FreeSpace::Clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * resolution_))));
  for (int k = 0; k <= steps; ++k) {
    if (!Passable(a + (b - a) * (static_cast<double>(k) / steps))) return false;
  }
  return true;
}

std::optional<Eigen::Vector2d> FreeSpace::NearestPassable(const Eigen::Vector2d& point, double radius_m) const {
  if (Passable(point)) return point;
  std::optional<Eigen::Vector2d> best;
  double best_distance = radius_m;
  ForCellsWithin(point, radius_m, [&](std::size_t i) {
    if (passable_[i] == 0) return;
    const Eigen::Vector2d centre = CentreOf(i);
    if (const double d = (centre - point).norm(); d <= best_distance) {
      best_distance = d;
      best = centre;
    }
  });
  return best;
}

void FreeSpace::ForCellsWithin(const Eigen::Vector2d& point, double radius_m,
                               const std::function<void(std::size_t)>& visit) const {
  if (!point.allFinite() || !(radius_m >= 0)) return;
  // Cell by cell, not by steps of a resolution from the point: those land on cell edges,
  // where rounding visits one cell twice and skips its neighbour.
  const Eigen::Vector2d low = (point - origin_).array() / resolution_ - radius_m / resolution_;
  const Eigen::Vector2d high = (point - origin_).array() / resolution_ + radius_m / resolution_;
  // Clamped before the cast: a point far off the map must not overflow an int.
  auto cell = [](double v, int32_t size) { return static_cast<int>(std::clamp(std::floor(v), 0.0, size - 1.0)); };
  const int x0 = cell(low.x(), width_), y0 = cell(low.y(), height_);
  const int x1 = cell(high.x(), width_), y1 = cell(high.y(), height_);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width_ + x;
      if ((CentreOf(i) - point).norm() <= radius_m) visit(i);
    }
  }
}

FreeSpace::Reach FreeSpace::From(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& targets) const {
  Reach reach;
  reach.space_ = this;
  reach.start_ = start;
  reach.distance_.assign(passable_.size(), kUnreached);
  reach.parent_.assign(passable_.size(), -1);
  const std::optional<std::size_t> first = IndexOf(start);
  if (!first || passable_[*first] == 0) return reach;
  std::vector<std::size_t> waiting;  // target cells not yet settled, sorted
  for (const Eigen::Vector2d& t : targets) {
    if (const std::optional<std::size_t> i = IndexOf(t); i && passable_[*i] != 0) waiting.push_back(*i);
  }
  std::sort(waiting.begin(), waiting.end());
  waiting.erase(std::unique(waiting.begin(), waiting.end()), waiting.end());
  const bool stop_at_targets = !targets.empty();
  using Entry = std::pair<float, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  reach.distance_[*first] = 0.0f;
  open.push({0.0f, *first});
  const auto diagonal = static_cast<float>(resolution_ * std::numbers::sqrt2);
  const auto side = static_cast<float>(resolution_);
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > reach.distance_[i]) continue;
    if (stop_at_targets) {
      if (auto w = std::lower_bound(waiting.begin(), waiting.end(), i); w != waiting.end() && *w == i) waiting.erase(w);
      if (waiting.empty()) break;
    }
    const int x = static_cast<int>(i % width_), y = static_cast<int>(i / width_);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
        const std::size_t n = static_cast<std::size_t>(ny) * width_ + nx;
        if (passable_[n] == 0) continue;
        const float next = d + (dx != 0 && dy != 0 ? diagonal : side);
        if (next < reach.distance_[n]) {
          reach.distance_[n] = next;
          reach.parent_[n] = static_cast<int32_t>(i);
          open.push({next, n});
        }
      }
    }
  }
  return reach;
}

bool FreeSpace::Reach::Reaches(const Eigen::Vector2d& point) const { return std::isfinite(DistanceTo(point)); }

double FreeSpace::Reach::DistanceTo(const Eigen::Vector2d& point) const {
  const std::optional<std::size_t> i = space_ ? space_->IndexOf(point) : std::nullopt;
  return i ? static_cast<double>(distance_[*i]) : std::numeric_limits<double>::infinity();
}

std::vector<Eigen::Vector2d> FreeSpace::Reach::PathTo(const Eigen::Vector2d& point) const {
  if (!Reaches(point)) return {};
  std::vector<Eigen::Vector2d> cells;
  for (int32_t i = static_cast<int32_t>(*space_->IndexOf(point)); i >= 0; i = parent_[static_cast<std::size_t>(i)]) {
    cells.push_back(space_->CentreOf(static_cast<std::size_t>(i)));
  }
  std::reverse(cells.begin(), cells.end());
  cells.front() = start_;
  cells.back() = point;
  return space_->Straighten(cells);
}

std::vector<Eigen::Vector2d> FreeSpace::Straighten(const std::vector<Eigen::Vector2d>& path) const {
  if (path.size() <= 2) return path;
  std::vector<Eigen::Vector2d> legs{path.front()};
  std::size_t from = 0;
  while (from + 1 < path.size()) {
    std::size_t to = from + 1;
    while (to + 1 < path.size() && Clear(path[from], path[to + 1])) ++to;
    legs.push_back(path[to]);
    from = to;
  }
  return legs;
}

}  // namespace semap
