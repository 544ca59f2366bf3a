#ifndef SEMAP_STORAGE_DICTIONARY_REPOSITORY_H_
#define SEMAP_STORAGE_DICTIONARY_REPOSITORY_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/recognition/online_dictionary.h"
#include "storage/database.h"

namespace semap::storage {

// A site's on-line dictionaries (thesis Algorithm 2), one per descriptor type. Words never
// change once made, so a save appends the words made since the last one.
class DictionaryRepository {
 public:
  explicit DictionaryRepository(Database& db) : db_(db) {}

  // Writes the dictionary's unstored words (and the dictionary row, on its first save) in
  // one transaction, or in the caller's. The caller marks them stored (MarkStored) once
  // that has committed; saving them again meanwhile is harmless, since a word never
  // changes. A stored dictionary of the same type with another threshold is
  // FAILED_PRECONDITION: its words would mean something else.
  absl::Status Save(absl::string_view site_id, const OnlineDictionary& dictionary);

  // Every dictionary of the site, words restored in id order. A word blob that is not a
  // whole number of floats, a gap in the ids or an unknown type is DATA_LOSS naming it.
  absl::StatusOr<std::vector<OnlineDictionary>> Load(absl::string_view site_id);

 private:
  Database& db_;
};

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_DICTIONARY_REPOSITORY_H_
