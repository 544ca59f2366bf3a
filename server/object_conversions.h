#ifndef SEMAP_SERVER_OBJECT_CONVERSIONS_H_
#define SEMAP_SERVER_OBJECT_CONVERSIONS_H_

// Object memory -> wire, for the Objects service and its events.

#include <set>
#include <vector>

#include "core/learning/cluster_memory.h"
#include "core/memory/look_suggestions.h"
#include "core/memory/object_memory.h"
#include "core/memory/object_queries.h"
#include "semap/v1/objects.pb.h"

namespace semap::server {

// A standing in the map API's terms.
void ToProto(const Standing& standing, v1::Standing& out);
v1::ObjectSummary ToSummary(const LearnedObject& object);
v1::Sighting ToProto(const ObjectSighting& sighting);
v1::Place ToProto(const RankedPlace& place, ObjectId object);
// The detail of a live object: its summary, what its models hold, its newest sightings
// (at most max_sightings) and its usual places as of `now`.
v1::ObjectDetail ToDetail(const LearnedObject& object, const ObjectMemory& objects, const ClusterMemory& learner,
                          std::size_t max_sightings, double now);
// What the object's models hold together: their union, views and clusters.
struct ModelTotals {
  GraphOfViews united;
  double views = 0;
  std::set<ClusterId> clusters;
};
ModelTotals TotalsOf(const LearnedObject& object, const ClusterMemory& learner);
// A look, with its object as it is now (it must be live in `objects`).
v1::LookSuggestion ToProto(const LookSuggestion& look, const ObjectMemory& objects, const ClusterMemory& learner);
// An event, with the object as it is now (a forgotten one: just its id).
v1::ObjectEvent ToProto(const ObjectEvent& event, const ObjectMemory& objects);
std::vector<v1::ObjectEvent> ToProto(const std::vector<ObjectEvent>& events, const ObjectMemory& objects);

}  // namespace semap::server

#endif  // SEMAP_SERVER_OBJECT_CONVERSIONS_H_
