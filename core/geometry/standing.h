#ifndef SEMAP_CORE_GEOMETRY_STANDING_H_
#define SEMAP_CORE_GEOMETRY_STANDING_H_

#include <algorithm>
#include <array>
#include <limits>
#include <string>

namespace semap {

// What holds a thing up, where a camera saw it: the floor, a surface (a table, a desk),
// or nothing seen (the laser sees a plane 30 cm up, not what a thing stands on).
enum class Support { kUnknown, kFloor, kSurface };

inline std::string SupportName(Support support) {
  switch (support) {
    case Support::kFloor: return "floor";
    case Support::kSurface: return "surface";
    case Support::kUnknown: break;
  }
  return "unknown";
}

// Where a thing stands in height: its lowest and highest points above the floor and what
// it stands on. Unknown (known = false) for what only the laser saw.
struct Standing {
  bool known = false;
  float bottom_m = 0.0f, top_m = 0.0f;
  Support support = Support::kUnknown;
  float support_height_m = 0.0f;  // the surface's height above the floor; 0 on the floor
  bool operator==(const Standing&) const = default;
};

// A track's views' standings summed up: what most of them stood on (the mean height of
// the surfaces they stood on), and the lowest and highest points any of them had.
class StandingTally {
 public:
  void Add(const Standing& view) {
    if (!view.known) return;
    ++votes_[static_cast<std::size_t>(view.support)];
    if (view.support == Support::kSurface) surface_height_sum_ += view.support_height_m;
    bottom_ = std::min(bottom_, view.bottom_m);
    top_ = std::max(top_, view.top_m);
  }
  Standing Summary() const {
    Standing s;
    const int views = votes_[0] + votes_[1] + votes_[2];
    if (views == 0) return s;
    s.known = true;
    s.bottom_m = bottom_;
    s.top_m = top_;
    // A known support outvotes unknown ones (views cut by the image's edge); between the
    // floor and a surface the majority holds, the floor on a tie.
    const int floor = votes_[static_cast<std::size_t>(Support::kFloor)];
    const int surface = votes_[static_cast<std::size_t>(Support::kSurface)];
    if (surface > floor) {
      s.support = Support::kSurface;
      s.support_height_m = static_cast<float>(surface_height_sum_ / surface);
    } else if (floor > 0) {
      s.support = Support::kFloor;
    }
    return s;
  }

 private:
  std::array<int, 3> votes_ = {0, 0, 0};  // by Support
  double surface_height_sum_ = 0.0;
  float bottom_ = std::numeric_limits<float>::max(), top_ = std::numeric_limits<float>::lowest();
};

}  // namespace semap

#endif  // SEMAP_CORE_GEOMETRY_STANDING_H_
