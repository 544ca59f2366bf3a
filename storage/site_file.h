#ifndef SEMAP_STORAGE_SITE_FILE_H_
#define SEMAP_STORAGE_SITE_FILE_H_

#include <memory>
#include <utility>

#include "storage/database.h"
#include "storage/dictionary_repository.h"
#include "storage/learner_repository.h"
#include "storage/map_tile_repository.h"
#include "storage/object_repository.h"
#include "storage/site_repository.h"

namespace semap::storage {

// One site's database file (storage/site_directory.h) and the repositories that read and
// write it. Its connection is the site's own, so sites store in parallel.
struct SiteFile {
  explicit SiteFile(std::unique_ptr<Database> database)
      : db(std::move(database)), sites(*db), tiles(*db), dictionaries(*db), learner(*db), objects(*db) {}

  std::unique_ptr<Database> db;  // declared first: the repositories below refer to it
  SiteRecord record;             // the site's own, as its file holds it
  SiteRepository sites;
  MapTileRepository tiles;
  DictionaryRepository dictionaries;
  LearnerRepository learner;
  ObjectRepository objects;
};

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_SITE_FILE_H_
