// ObjectMemory::CheckInvariants: what every step must leave true, checked after every
// step by the tests (as graph_clusterer_test.cc checks the learner's memory).

#include <set>

#include "absl/strings/str_cat.h"
#include "core/memory/object_memory.h"

namespace semap {

absl::Status ObjectMemory::CheckInvariants(const ClusterMemory& memory) const {
  // Every model is owned once, by a live object that lists it, and the learner has it.
  std::size_t listed = 0;
  for (const auto& [id, object] : objects_) {
    if (id != object.id) return absl::InternalError(absl::StrCat("object ", id, " is stored as ", object.id));
    if (!object.alive() && !object.models.empty()) {
      return absl::InternalError(absl::StrCat("object ", id, " was merged into ", object.merged_into, " but owns models"));
    }
    for (ModelId m : object.models) {
      if (OwnerOf(m) != id) {
        return absl::InternalError(absl::StrCat("object ", id, " lists model ", m, " owned by ", OwnerOf(m)));
      }
      if (!memory.HasModel(m)) return absl::InternalError(absl::StrCat("object ", id, " owns model ", m, " the learner forgot"));
    }
    listed += object.models.size();
  }
  if (listed != owner_.size()) {
    return absl::InternalError(absl::StrCat(owner_.size(), " models have owners but objects list ", listed));
  }
  // Lineage: following merges never loops. It ends at a live object, or at one that was
  // forgotten since (the learner forgot all it had), which Find reports as unknown.
  for (const auto& [id, object] : objects_) {
    ObjectId at = id;
    for (std::size_t steps = 0; objects_.contains(at) && !objects_.at(at).alive(); ++steps) {
      if (steps > objects_.size()) return absl::InternalError(absl::StrCat("object ", id, "'s lineage loops"));
      at = objects_.at(at).merged_into;
    }
  }
  // Names: unique among live objects, each found by its name.
  std::set<std::string> names;
  for (const auto& [id, object] : objects_) {
    if (!object.alive() || object.label.empty()) continue;
    if (!names.insert(object.label).second) {
      return absl::InternalError(absl::StrCat("two live objects are named \"", object.label, "\""));
    }
    const LearnedObject* named = FindByLabel(object.label);
    if (named == nullptr || named->id != id) {
      return absl::InternalError(absl::StrCat("the name \"", object.label, "\" does not find object ", id));
    }
  }
  // The index is what the owned models hold.
  ObjectIndex rebuilt;
  for (const auto& [model, object] : owner_) rebuilt.Add(object, memory.model(model).graph);
  if (!(rebuilt == index_)) return absl::InternalError("the object index differs from one rebuilt from the models");
  return absl::OkStatus();
}

}  // namespace semap
