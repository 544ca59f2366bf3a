#ifndef SEMAP_CORE_MEMORY_PEOPLE_COUNTS_H_
#define SEMAP_CORE_MEMORY_PEOPLE_COUNTS_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include <Eigen/Core>

namespace semap {

// People are not objects to find (issue 27, item 5): what a building's service can say of
// them is how many were seen where and when. A count of sightings (ended tracks of things
// that moved on their own) per square of the map and hour: a person crossing a room in
// two tracks counts twice, and a person is never told from another.
struct PeopleCountOptions {
  // The squares counted in: about a room's size, until the map is segmented into rooms.
  double cell_m = 4.0;
  double hour_s = 3600.0;
  // Hours older than this are dropped: the counts of a site stay bounded, whatever runs.
  double keep_s = 30 * 24 * 3600.0;
};

struct PeopleCount {
  int64_t hour = 0;  // floor(server time / hour_s): hours since the Unix epoch
  int32_t cell_x = 0, cell_y = 0;  // floor(map x / cell_m), floor(map y / cell_m)
  int64_t sightings = 0;

  auto Key() const { return std::tuple(hour, cell_x, cell_y); }
};

class PeopleCounts {
 public:
  using Key = std::tuple<int64_t, int32_t, int32_t>;

  explicit PeopleCounts(const PeopleCountOptions& options) : options_(options) {}

  // A track of a thing that moved on its own, its footprint at `where` (map frame), ended
  // at `now` (server clock). Hours past keep_s before `now` are dropped.
  void Add(const Eigen::Vector2d& where, double now);
  // A count as stored (not dirty).
  void Restore(const PeopleCount& count);

  // The counts of the hours that overlap [since, until), oldest first, at most `max`.
  std::vector<PeopleCount> Between(double since, double until, std::size_t max) const;

  // For storage: the counts changed and those dropped since the last ClearDirty.
  std::vector<PeopleCount> Changed() const;
  const std::set<Key>& dropped() const { return dropped_; }
  void ClearDirty();

  const PeopleCountOptions& options() const { return options_; }
  std::size_t size() const { return counts_.size(); }

 private:
  void DropBefore(int64_t hour);

  PeopleCountOptions options_;
  std::map<Key, int64_t> counts_;
  std::set<Key> changed_, dropped_;
};

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_PEOPLE_COUNTS_H_
