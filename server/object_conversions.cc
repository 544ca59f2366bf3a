#include "server/object_conversions.h"

namespace semap::server {

void ToProto(const Standing& standing, v1::Standing& out) {
  out.set_support(standing.support == Support::kFloor     ? v1::Standing::SUPPORT_FLOOR
                  : standing.support == Support::kSurface ? v1::Standing::SUPPORT_SURFACE
                                                          : v1::Standing::SUPPORT_UNKNOWN);
  out.set_support_height(standing.support_height_m);
  out.set_bottom(standing.bottom_m);
  out.set_top(standing.top_m);
}

v1::ObjectSummary ToSummary(const LearnedObject& object) {
  v1::ObjectSummary s;
  s.set_object_id(object.id);
  s.set_label(object.label);
  s.set_model_count(static_cast<uint32_t>(object.models.size()));
  s.set_sighting_count(object.sighting_count);
  s.set_created_at(object.created_at);
  s.set_moves_on_its_own(object.moves_on_its_own);
  if (object.last) {
    s.set_has_position(true);
    s.mutable_last_position()->set_x(object.last->position.x());
    s.mutable_last_position()->set_y(object.last->position.y());
    s.set_last_seen(object.last->seen_at);
    if (object.last->standing.known) ToProto(object.last->standing, *s.mutable_last_standing());
  }
  return s;
}

v1::Sighting ToProto(const ObjectSighting& sighting) {
  v1::Sighting s;
  s.mutable_position()->set_x(sighting.position.x());
  s.mutable_position()->set_y(sighting.position.y());
  s.set_seen_at(sighting.seen_at);
  s.set_confidence(sighting.score);
  s.set_session_id(sighting.session_id);
  s.set_robot_time(sighting.robot_time);
  s.set_track_id(sighting.track_id);
  s.set_moved(sighting.moved);
  if (sighting.standing.known) ToProto(sighting.standing, *s.mutable_standing());
  return s;
}

v1::Place ToProto(const RankedPlace& place, ObjectId object) {
  v1::Place p;
  p.set_object_id(object);
  p.mutable_position()->set_x(place.position.x());
  p.mutable_position()->set_y(place.position.y());
  p.set_last_seen(place.last_seen);
  p.set_confidence(place.confidence);
  p.set_sightings(place.sightings);
  p.set_last_place(place.last_place);
  p.set_seen_gone(place.seen_gone);
  return p;
}

ModelTotals TotalsOf(const LearnedObject& object, const ClusterMemory& learner) {
  ModelTotals totals;
  for (ModelId m : object.models) {
    if (!learner.HasModel(m)) continue;
    totals.united = Union(totals.united, learner.model(m).graph);
    totals.views += learner.model(m).length;
    if (const ClusterId c = learner.ClusterOf(m)) totals.clusters.insert(c);
  }
  return totals;
}

v1::ObjectDetail ToDetail(const LearnedObject& object, const ObjectMemory& objects, const ClusterMemory& learner,
                          std::size_t max_sightings, double now) {
  v1::ObjectDetail d;
  *d.mutable_summary() = ToSummary(object);
  const ModelTotals totals = TotalsOf(object, learner);
  d.set_view_count(static_cast<uint32_t>(totals.views));
  d.set_model_size(static_cast<uint32_t>(totals.united.size()));
  d.set_cluster_count(static_cast<uint32_t>(totals.clusters.size()));
  for (std::size_t k = 0; k < object.recent.size() && k < max_sightings; ++k) *d.add_sightings() = ToProto(object.recent[k]);
  d.set_split_from(object.split_from);
  for (const auto& [id, other] : objects.objects()) {
    if (other.merged_into == object.id) d.add_merged_from(id);
  }
  for (const RankedPlace& p : RankPlaces(object, now, objects.options().places.max_places + 1, objects.options().places,
                                         objects.Missing(object.id))) {
    *d.add_places() = ToProto(p, object.id);
  }
  return d;
}

v1::LookSuggestion ToProto(const LookSuggestion& look, const ObjectMemory& objects, const ClusterMemory& learner) {
  v1::LookSuggestion l;
  const LearnedObject& object = *objects.Find(look.object);
  *l.mutable_object() = ToSummary(object);
  for (LookReason r : look.reasons) {
    switch (r) {
      case LookReason::kMayBeGoneThing: l.add_reasons(v1::LookSuggestion::REASON_MAY_BE_GONE_THING); break;
      case LookReason::kAlikeAnother: l.add_reasons(v1::LookSuggestion::REASON_ALIKE_ANOTHER); break;
      case LookReason::kPartlySeen: l.add_reasons(v1::LookSuggestion::REASON_PARTLY_SEEN); break;
    }
  }
  l.set_related_object_id(look.related);
  l.set_related_likeness(look.related_likeness);
  l.set_seen_from_share(SeenShare(look.seen_from));
  l.set_model_size(static_cast<uint32_t>(TotalsOf(object, learner).united.size()));
  for (const Pose2& p : look.route) {
    v1::Pose2D* pose = l.add_route();
    pose->set_x(p.x);
    pose->set_y(p.y);
    pose->set_theta(p.theta);
  }
  l.set_approach_m(look.approach_m);
  l.set_look_m(look.look_m);
  l.set_why(look.why);
  return l;
}

v1::ObjectEvent ToProto(const ObjectEvent& event, const ObjectMemory& objects) {
  v1::ObjectEvent e;
  switch (event.kind) {
    case ObjectEvent::Kind::kNew: e.set_kind(v1::ObjectEvent::KIND_NEW); break;
    case ObjectEvent::Kind::kMoved: e.set_kind(v1::ObjectEvent::KIND_MOVED); break;
    case ObjectEvent::Kind::kLabelled: e.set_kind(v1::ObjectEvent::KIND_LABELLED); break;
    case ObjectEvent::Kind::kMerged: e.set_kind(v1::ObjectEvent::KIND_MERGED); break;
    case ObjectEvent::Kind::kSplit: e.set_kind(v1::ObjectEvent::KIND_SPLIT); break;
    case ObjectEvent::Kind::kForgotten: e.set_kind(v1::ObjectEvent::KIND_FORGOTTEN); break;
  }
  auto it = objects.objects().find(event.object);
  if (it != objects.objects().end()) {
    *e.mutable_object() = ToSummary(it->second);
  } else {
    e.mutable_object()->set_object_id(event.object);
  }
  for (ObjectId r : event.related) e.add_related_object_ids(r);
  e.set_at(event.at);
  return e;
}

std::vector<v1::ObjectEvent> ToProto(const std::vector<ObjectEvent>& events, const ObjectMemory& objects) {
  std::vector<v1::ObjectEvent> out;
  out.reserve(events.size());
  for (const ObjectEvent& e : events) out.push_back(ToProto(e, objects));
  return out;
}

}  // namespace semap::server
