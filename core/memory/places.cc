#include "core/memory/places.h"

#include <algorithm>
#include <cmath>

namespace semap {
namespace {

void Evict(std::vector<UsualPlace>& places, const PlaceOptions& options) {
  while (places.size() > options.max_places) {
    auto least = std::min_element(places.begin(), places.end(), [](const UsualPlace& a, const UsualPlace& b) {
      return a.count != b.count ? a.count < b.count : a.last_seen < b.last_seen;
    });
    places.erase(least);
  }
}

void Absorb(std::vector<UsualPlace>& places, const UsualPlace& place, const PlaceOptions& options) {
  UsualPlace* nearest = nullptr;
  double best = options.radius_m;
  for (UsualPlace& p : places) {
    const double d = (p.position - place.position).norm();
    if (d <= best) {
      best = d;
      nearest = &p;
    }
  }
  if (nearest == nullptr) {
    places.push_back(place);
    Evict(places, options);
    return;
  }
  const double total = nearest->count + place.count;
  nearest->position = (nearest->position * nearest->count + place.position * place.count) / total;
  nearest->count += place.count;
  nearest->last_seen = std::max(nearest->last_seen, place.last_seen);
}

}  // namespace

void AddToPlaces(std::vector<UsualPlace>& places, const Eigen::Vector2d& position, double seen_at,
                 const PlaceOptions& options) {
  Absorb(places, UsualPlace{position, 1, seen_at}, options);
}

void MergePlaces(std::vector<UsualPlace>& into, const std::vector<UsualPlace>& from, const PlaceOptions& options) {
  for (const UsualPlace& p : from) Absorb(into, p, options);
}

double PlaceConfidence(double share, double last_seen, double now, const PlaceOptions& options) {
  const double age = std::max(0.0, now - last_seen);
  return std::clamp(share, 0.0, 1.0) * std::exp2(-age / options.half_life_s);
}

}  // namespace semap
