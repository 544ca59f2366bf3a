#include "core/perception/own_motion.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace semap {
namespace {

// Where a track saw something in a span of time: cells of half the comparison distance,
// each with how many points of the span it holds. A point is near what was seen when a
// held cell's centre lies within the distance (to a cell's precision).
class SeenSurfaces {
 public:
  explicit SeenSurfaces(double near_m) : near_m_(near_m), cell_m_(near_m / 2) {}

  void Add(const Eigen::Vector2d& p) { ++cells_[Key(Cell(p.x()), Cell(p.y()))]; }
  void Remove(const Eigen::Vector2d& p) {
    const auto it = cells_.find(Key(Cell(p.x()), Cell(p.y())));
    if (it != cells_.end() && --it->second == 0) cells_.erase(it);
  }

  bool Near(const Eigen::Vector2d& p) const {
    const int64_t cx = Cell(p.x()), cy = Cell(p.y());
    for (int64_t dx = -kReach; dx <= kReach; ++dx) {
      for (int64_t dy = -kReach; dy <= kReach; ++dy) {
        const Eigen::Vector2d centre((cx + dx + 0.5) * cell_m_, (cy + dy + 0.5) * cell_m_);
        if ((centre - p).norm() <= near_m_ && cells_.contains(Key(cx + dx, cy + dy))) return true;
      }
    }
    return false;
  }

 private:
  static constexpr int64_t kReach = 2;  // cells of half the distance: two each way cover it
  int64_t Cell(double v) const { return static_cast<int64_t>(std::floor(v / cell_m_)); }
  // A track's cells lie within metres of each other: 32 bits a coordinate is plenty.
  static uint64_t Key(int64_t x, int64_t y) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(x)) << 32) | static_cast<uint32_t>(y);
  }

  double near_m_;
  double cell_m_;
  std::unordered_map<uint64_t, int> cells_;
};

// Which of each view's points are clear of the static map's walls, looked up once: a flag
// a point, not a copy of the points (a long track's copy was megabytes, made as it ended).
class ClearOfWalls {
 public:
  ClearOfWalls(const Track& track, const DistanceField& static_map, double clearance_m) : track_(track) {
    first_.reserve(track.views.size() + 1);
    for (const TrackView& view : track.views) {
      first_.push_back(clear_.size());
      std::size_t count = 0;
      view.ForEachPoint([&](const Eigen::Vector2d& p) {
        const bool clear = static_map.Distance(p) > clearance_m;
        clear_.push_back(clear);
        count += clear;
      });
      counts_.push_back(count);
    }
    first_.push_back(clear_.size());
  }
  // How many of view v's points are clear.
  std::size_t Count(std::size_t v) const { return counts_[v]; }
  // Calls visit(point) for each of view v's clear points, in order.
  template <typename Visit>
  void ForEach(std::size_t v, Visit&& visit) const {
    std::size_t i = first_[v];
    track_.views[v].ForEachPoint([&](const Eigen::Vector2d& p) {
      if (clear_[i++]) visit(p);
    });
  }

 private:
  const Track& track_;
  std::vector<bool> clear_;         // every view's points, in order
  std::vector<std::size_t> first_;  // first_[v]: view v's first point in clear_
  std::vector<std::size_t> counts_;
};

}  // namespace

std::optional<double> StillShare(const Track& track, const DistanceField& static_map, const OwnMotionOptions& options) {
  // Each view is compared with the views of [t - lag - window, t - lag]: what stood still
  // is there again, while a walker pacing up and down only meets its older steps.
  const ClearOfWalls clear(track, static_map, options.wall_clearance_m);
  SeenSurfaces seen(options.same_surface_m);
  std::size_t added = 0, removed = 0;  // views [removed, added) are in `seen`
  std::size_t compared = 0;
  double share_sum = 0.0;
  for (std::size_t v = 0; v < track.views.size(); ++v) {
    const double t = track.views[v].time;
    for (; added < v && track.views[added].time <= t - options.lag_s; ++added) {
      clear.ForEach(added, [&](const Eigen::Vector2d& p) { seen.Add(p); });
    }
    for (; removed < added && track.views[removed].time < t - options.lag_s - options.window_s; ++removed) {
      clear.ForEach(removed, [&](const Eigen::Vector2d& p) { seen.Remove(p); });
    }
    if (removed == added || clear.Count(v) == 0) continue;
    std::size_t still = 0;
    clear.ForEach(v, [&](const Eigen::Vector2d& p) { still += seen.Near(p); });
    ++compared;
    share_sum += static_cast<double>(still) / static_cast<double>(clear.Count(v));
  }
  if (compared < options.min_views_compared) return std::nullopt;
  return share_sum / static_cast<double>(compared);
}

double TrackTravel(const Track& track) {
  double farthest = 0.0;
  for (const TrackView& view : track.views) {
    farthest = std::max(farthest, (view.detection.centroid - track.views.front().detection.centroid).norm());
  }
  return farthest;
}

bool MovesOnItsOwn(const Track& track, const DistanceField& static_map, const OwnMotionOptions& options) {
  if (TrackTravel(track) > options.travel_m) return true;
  const std::optional<double> still = StillShare(track, static_map, options);
  return still && *still < options.max_still_share;
}

}  // namespace semap
