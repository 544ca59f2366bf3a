#include "core/memory/object_queries.h"

#include <algorithm>

namespace semap {
namespace {

bool Passes(const LearnedObject& object, const ObjectFilter& filter) {
  if (!object.alive()) return false;
  if (object.moves_on_its_own && !filter.include_moving) return false;
  if (filter.labels == ObjectFilter::Labels::kLabelled && object.label.empty()) return false;
  if (filter.labels == ObjectFilter::Labels::kUnlabelled && !object.label.empty()) return false;
  if (filter.seen_since > 0 && (!object.last || object.last->seen_at < filter.seen_since)) return false;
  if (filter.region) {
    if (!object.last) return false;
    const Eigen::Vector2d& p = object.last->position;
    const auto& [low, high] = *filter.region;
    if (p.x() < low.x() || p.y() < low.y() || p.x() > high.x() || p.y() > high.y()) return false;
  }
  return true;
}

}  // namespace

ObjectPage ListObjects(const ObjectMemory& memory, const ObjectFilter& filter, ObjectId after, std::size_t limit) {
  ObjectPage page;
  for (auto it = memory.objects().upper_bound(after); it != memory.objects().end(); ++it) {
    if (!Passes(it->second, filter)) continue;
    if (page.objects.size() == limit) {
      page.next_after = page.objects.back()->id;
      break;
    }
    page.objects.push_back(&it->second);
  }
  return page;
}

std::vector<const LearnedObject*> ObjectsNear(const ObjectMemory& memory, const Eigen::Vector2d& point,
                                              double radius, std::size_t limit, bool include_moving) {
  std::vector<std::pair<double, const LearnedObject*>> near;
  for (const auto& [id, place] : memory.LastPlaces()) {
    const double d = (place - point).norm();
    if (d > radius) continue;
    const LearnedObject& object = memory.objects().at(id);
    if (include_moving || !object.moves_on_its_own) near.emplace_back(d, &object);
  }
  std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second->id < b.second->id;
  });
  std::vector<const LearnedObject*> objects;
  for (std::size_t k = 0; k < near.size() && k < limit; ++k) objects.push_back(near[k].second);
  return objects;
}

std::vector<RankedPlace> RankPlaces(const LearnedObject& object, double now, std::size_t limit,
                                    const PlaceOptions& options, bool seen_gone) {
  std::vector<RankedPlace> ranked;
  if (!object.last || limit == 0) return ranked;
  const Eigen::Vector2d last = object.last->position;
  uint64_t total = 0;
  uint32_t at_last = 0;
  for (const UsualPlace& p : object.places) {
    total += p.count;
    if ((p.position - last).norm() <= options.radius_m) at_last = std::max(at_last, p.count);
  }
  ranked.push_back({last, object.last->seen_at,
                    seen_gone ? 0.0 : PlaceConfidence(1.0, object.last->seen_at, now, options),
                    std::max<uint32_t>(at_last, 1), true, seen_gone});
  std::vector<RankedPlace> usual;
  for (const UsualPlace& p : object.places) {
    if ((p.position - last).norm() <= options.radius_m) continue;  // that is the last place
    const double share = total ? static_cast<double>(p.count) / static_cast<double>(total) : 0.0;
    usual.push_back({p.position, p.last_seen, PlaceConfidence(share, p.last_seen, now, options), p.count, false});
  }
  std::sort(usual.begin(), usual.end(), [](const RankedPlace& a, const RankedPlace& b) {
    return a.confidence != b.confidence ? a.confidence > b.confidence : a.last_seen > b.last_seen;
  });
  for (const RankedPlace& p : usual) {
    if (ranked.size() >= limit) break;
    ranked.push_back(p);
  }
  return ranked;
}

}  // namespace semap
