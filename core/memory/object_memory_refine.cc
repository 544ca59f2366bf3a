// ObjectMemory's part in refining with hindsight (core/memory/refinement.h): objects held
// apart, split off, and models taken apart.

#include <algorithm>

#include "core/memory/object_memory.h"

namespace semap {

bool ObjectMemory::HeldApart(ObjectId a, ObjectId b) const {
  if (apart_.empty()) return false;
  const LearnedObject* x = Find(a);
  const LearnedObject* y = Find(b);
  return x != nullptr && y != nullptr && x != y && apart_.contains(std::minmax(x->id, y->id));
}

void ObjectMemory::HoldApart(ObjectId a, ObjectId b) {
  const LearnedObject* x = Find(a);
  const LearnedObject* y = Find(b);
  if (x == nullptr || y == nullptr || x == y) return;
  if (apart_.insert(std::minmax(x->id, y->id)).second) dirty_.apart = true;
}

void ObjectMemory::ReleaseApart(ObjectId a, ObjectId b) {
  const LearnedObject* x = Find(a);
  const LearnedObject* y = Find(b);
  if (x == nullptr || y == nullptr || x == y) return;
  if (apart_.erase(std::minmax(x->id, y->id)) > 0) dirty_.apart = true;
}

void ObjectMemory::ForgetApart(ObjectId forgotten) {
  for (auto it = apart_.begin(); it != apart_.end();) {
    if (it->first == forgotten || it->second == forgotten) {
      it = apart_.erase(it);
      dirty_.apart = true;
    } else {
      ++it;
    }
  }
}

void ObjectMemory::KeepApartAfterMerge(ObjectId gone, ObjectId keeper) {
  std::vector<ObjectId> others;
  for (auto it = apart_.begin(); it != apart_.end();) {
    if (it->first == gone || it->second == gone) {
      others.push_back(it->first == gone ? it->second : it->first);
      it = apart_.erase(it);
    } else {
      ++it;
    }
  }
  for (ObjectId other : others) {
    if (other != keeper) apart_.insert(std::minmax(other, keeper));
  }
  if (!others.empty()) dirty_.apart = true;
}

ObjectId ObjectMemory::Merge(ObjectId a, ObjectId b, double now, std::vector<ObjectEvent>& events) {
  const LearnedObject* x = Find(a);
  const LearnedObject* y = Find(b);
  if (x == nullptr || y == nullptr || x == y) return 0;
  return MergeObjects(x->id, y->id, now, events);
}

void ObjectMemory::Transfer(ModelId model, ObjectId to) {
  const ObjectId from = OwnerOf(model);
  if (from == to || from == 0) return;
  objects_.at(from).models.erase(model);
  objects_.at(to).models.insert(model);
  owner_[model] = to;
  if (auto graph = graphs_.find(model); graph != graphs_.end()) {
    index_.Remove(from, graph->second);
    index_.Add(to, graph->second);
  }
  dirty_.models.insert(model);
  dirty_.objects.insert(from);
  dirty_.objects.insert(to);
}

void ObjectMemory::ReplaceModel(ModelId old, const std::vector<std::pair<ModelId, ObjectId>>& owned_by,
                                const ClusterMemory& memory) {
  if (const ObjectId owner = OwnerOf(old)) {
    objects_.at(owner).models.erase(old);
    if (auto graph = graphs_.find(old); graph != graphs_.end()) {
      index_.Remove(owner, graph->second);
      graphs_.erase(graph);
    }
    owner_.erase(old);
    dirty_.objects.insert(owner);
  }
  dirty_.models.insert(old);
  for (const auto& [model, object] : owned_by) {
    if (!memory.HasModel(model) || !objects_.contains(object) || !objects_.at(object).alive()) continue;
    const GraphOfViews& graph = graphs_.insert_or_assign(model, memory.model(model).graph).first->second;
    owner_[model] = object;
    objects_.at(object).models.insert(model);
    index_.Add(object, graph);
    dirty_.models.insert(model);
    dirty_.objects.insert(object);
  }
}

void ObjectMemory::RemakeHistory(LearnedObject& object, const std::vector<ObjectSighting>& seen) {
  if (seen.empty()) return;
  object.places.clear();
  object.recent.clear();
  for (const ObjectSighting& s : seen) {
    AddToPlaces(object.places, s.position, s.seen_at, options_.places);
    object.recent.push_front(s);
    object.recent.front().object = object.id;
    if (object.recent.size() > options_.recent_sightings) object.recent.pop_back();
  }
  object.last = object.recent.front();
  // The sides seen where it stands: of the sightings since it last moved.
  object.seen_from = 0;
  for (auto s = seen.rbegin(); s != seen.rend(); ++s) {
    if ((s->position - object.last->position).norm() > options_.moved_distance_m) break;
    object.seen_from |= s->seen_from;
  }
  object.seen_gone_at = 0.0;
  watched_.erase(object.id);
  last_places_stale_ = true;
  dirty_.objects.insert(object.id);
}

ObjectId ObjectMemory::SplitOff(ObjectId from, const std::set<ModelId>& models, const std::vector<ObjectSighting>& moved,
                                const std::vector<ObjectSighting>& kept, double now, std::vector<ObjectEvent>& events) {
  const ObjectId id = next_id_++;
  LearnedObject& part = objects_[id];
  part.id = id;
  // It was there from its first sighting: what appeared after that cannot be it moved.
  part.created_at = moved.empty() ? now : moved.front().seen_at;
  part.split_from = from;
  for (ModelId m : models) Transfer(m, id);
  LearnedObject& source = objects_.at(from);
  const uint64_t taken = std::min<uint64_t>(moved.size(), source.sighting_count);
  source.sighting_count -= taken;
  part.sighting_count = moved.size();
  // Which sightings of the source were of what went, and stay with it only if it keeps none.
  const bool source_had_seen_gone = source.seen_gone_at > 0.0;
  if (!kept.empty()) {
    const double gone_at = source.seen_gone_at;
    RemakeHistory(source, kept);
    // Seen gone after its last kept sighting: still gone from there.
    if (source_had_seen_gone && gone_at > source.last->seen_at) source.seen_gone_at = gone_at;
  }
  RemakeHistory(part, moved);
  for (const ObjectSighting& s : moved) dirty_.moved_tracks.push_back({s.session_id, s.track_id, id});
  dirty_.objects.insert(id);
  dirty_.objects.insert(from);
  HoldApart(from, id);
  events.push_back({ObjectEvent::Kind::kSplit, id, {from}, now});
  return id;
}

}  // namespace semap
