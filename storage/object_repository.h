#ifndef SEMAP_STORAGE_OBJECT_REPOSITORY_H_
#define SEMAP_STORAGE_OBJECT_REPOSITORY_H_

#include <cstddef>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/memory/object_memory.h"
#include "storage/database.h"

namespace semap::storage {

// A site's object memory: objects with their names and lineage, which models each owns,
// their usual places, and every sighting. Save writes what the memory marks dirty, and
// joins the caller's transaction, so that objects are stored with the learning step that
// changed them.
class ObjectRepository {
 public:
  explicit ObjectRepository(Database& db) : db_(db) {}

  absl::Status Save(absl::string_view site_id, const ObjectMemory& memory);
  // Restores into an empty memory; each object with its `recent_sightings` newest
  // sightings. Inconsistencies are DATA_LOSS naming them.
  absl::Status Load(absl::string_view site_id, ObjectMemory& memory);

  // A site's sightings of one object, newest first, at most `limit`.
  absl::StatusOr<std::vector<ObjectSighting>> Sightings(absl::string_view site_id, ObjectId object,
                                                        std::size_t limit);

 private:
  absl::Status SaveObjects(absl::string_view site_id, const ObjectMemory& memory);
  absl::Status SaveSightings(absl::string_view site_id, const ObjectMemory& memory);
  absl::Status SaveModels(absl::string_view site_id, const ObjectMemory& memory);
  absl::Status SavePlaces(absl::string_view site_id, const ObjectMemory& memory);
  absl::Status DeleteForgotten(absl::string_view site_id, const ObjectMemory& memory);
  absl::Status SaveHeldApart(absl::string_view site_id, const ObjectMemory& memory);
  absl::Status LoadHeldApart(absl::string_view site_id, ObjectMemory& memory);
  absl::Status SavePeople(absl::string_view site_id, const ObjectMemory& memory);
  absl::Status LoadPeople(absl::string_view site_id, ObjectMemory& memory);

  absl::StatusOr<std::map<ObjectId, LearnedObject>> LoadObjects(absl::string_view site_id);
  absl::Status LoadModels(absl::string_view site_id, std::map<ObjectId, LearnedObject>& objects);
  absl::Status LoadPlaces(absl::string_view site_id, std::map<ObjectId, LearnedObject>& objects);
  absl::Status LoadRecent(absl::string_view site_id, std::size_t per_object,
                          std::map<ObjectId, LearnedObject>& objects);

  Database& db_;
};

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_OBJECT_REPOSITORY_H_
