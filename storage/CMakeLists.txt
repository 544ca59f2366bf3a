# SQLite persistence of core types: schema, migrations, one repository per aggregate, one
# file per site under a data directory.
add_library(semap_storage STATIC
  database.cc
  statement.cc
  write_faults.cc
  migrations.cc
  site_repository.cc
  map_tile_repository.cc
  dictionary_repository.cc
  graph_codec.cc
  learner_repository.cc
  object_repository.cc
  site_directory.cc
  site_tables.cc
  single_file_import.cc
)
target_include_directories(semap_storage PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_storage PUBLIC semap_core SQLite::SQLite3 absl::status absl::statusor)
semap_warnings(semap_storage)
