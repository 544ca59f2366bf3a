#include "core/memory/people_counts.h"

#include <limits>
#include <cmath>

namespace semap {

void PeopleCounts::Add(const Eigen::Vector2d& where, double now) {
  const int64_t hour = static_cast<int64_t>(std::floor(now / options_.hour_s));
  DropBefore(static_cast<int64_t>(std::floor((now - options_.keep_s) / options_.hour_s)));
  const Key key{hour, static_cast<int32_t>(std::floor(where.x() / options_.cell_m)),
                static_cast<int32_t>(std::floor(where.y() / options_.cell_m))};
  ++counts_[key];
  changed_.insert(key);
  dropped_.erase(key);
}

void PeopleCounts::Restore(const PeopleCount& count) { counts_[count.Key()] = count.sightings; }

std::vector<PeopleCount> PeopleCounts::Between(double since, double until, std::size_t max) const {
  const int64_t first = static_cast<int64_t>(std::floor(since / options_.hour_s));
  const int64_t end = static_cast<int64_t>(std::ceil(until / options_.hour_s));
  constexpr int32_t kLowest = std::numeric_limits<int32_t>::min();
  std::vector<PeopleCount> out;
  for (auto it = counts_.lower_bound(Key{first, kLowest, kLowest}); it != counts_.end() && out.size() < max; ++it) {
    const auto& [hour, x, y] = it->first;
    if (hour >= end) break;
    out.push_back({hour, x, y, it->second});
  }
  return out;
}

std::vector<PeopleCount> PeopleCounts::Changed() const {
  std::vector<PeopleCount> out;
  for (const Key& key : changed_) {
    const auto it = counts_.find(key);
    if (it != counts_.end()) out.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), it->second});
  }
  return out;
}

void PeopleCounts::ClearDirty() {
  changed_.clear();
  dropped_.clear();
}

void PeopleCounts::DropBefore(int64_t hour) {
  while (!counts_.empty() && std::get<0>(counts_.begin()->first) < hour) {
    dropped_.insert(counts_.begin()->first);
    changed_.erase(counts_.begin()->first);
    counts_.erase(counts_.begin());
  }
}

}  // namespace semap
