#include "storage/migrations.h"

#include <algorithm>
#include <chrono>

#include "absl/strings/str_cat.h"
#include "storage/database.h"

namespace semap::storage {
namespace {

constexpr absl::string_view kSchemaV1 = R"sql(
-- A site is one building's map and everything learned in it.
CREATE TABLE sites (
  site_id      TEXT PRIMARY KEY,
  display_name TEXT NOT NULL DEFAULT '',
  resolution_m REAL NOT NULL CHECK (resolution_m > 0),
  created_at   REAL NOT NULL
) STRICT;

-- One run of one robot in a site.
CREATE TABLE sessions (
  site_id         TEXT NOT NULL REFERENCES sites (site_id) ON DELETE CASCADE,
  session_id      TEXT NOT NULL,
  robot_id        TEXT NOT NULL DEFAULT '',
  started_at      REAL NOT NULL,
  last_frame_at   REAL NOT NULL,
  frames_accepted INTEGER NOT NULL DEFAULT 0,
  frames_rejected INTEGER NOT NULL DEFAULT 0,
  last_sequence   INTEGER NOT NULL DEFAULT 0,
  last_timestamp  REAL NOT NULL,
  PRIMARY KEY (site_id, session_id)
) STRICT;

-- The static map in 64 x 64 cell tiles; `cells` holds float32 log-odds, NaN = unobserved.
CREATE TABLE map_tiles (
  site_id    TEXT NOT NULL REFERENCES sites (site_id) ON DELETE CASCADE,
  layer      TEXT NOT NULL,
  tile_x     INTEGER NOT NULL,
  tile_y     INTEGER NOT NULL,
  cells      BLOB NOT NULL,
  updated_at REAL NOT NULL,
  PRIMARY KEY (site_id, layer, tile_x, tile_y)
) STRICT;

-- On-line dictionaries (thesis Algorithm 2), one per descriptor type and site.
CREATE TABLE dictionaries (
  dictionary_id   INTEGER PRIMARY KEY,
  site_id         TEXT NOT NULL REFERENCES sites (site_id) ON DELETE CASCADE,
  descriptor_type TEXT NOT NULL,
  threshold       REAL NOT NULL,
  UNIQUE (site_id, descriptor_type)
) STRICT;

CREATE TABLE words (
  dictionary_id INTEGER NOT NULL REFERENCES dictionaries (dictionary_id) ON DELETE CASCADE,
  word_id       INTEGER NOT NULL,
  descriptor    BLOB NOT NULL,
  PRIMARY KEY (dictionary_id, word_id)
) STRICT;

-- One observation = one track's graph-of-views model (thesis 5.3.2).
CREATE TABLE observations (
  observation_id INTEGER PRIMARY KEY,
  site_id        TEXT NOT NULL REFERENCES sites (site_id) ON DELETE CASCADE,
  session_id     TEXT NOT NULL,
  track_id       INTEGER NOT NULL,
  started_at     REAL NOT NULL,
  ended_at       REAL NOT NULL,
  view_count     INTEGER NOT NULL,
  model          BLOB NOT NULL
) STRICT;

-- Clusters of observations: the learned objects (thesis chapter 6).
CREATE TABLE objects (
  object_id    INTEGER PRIMARY KEY,
  site_id      TEXT NOT NULL REFERENCES sites (site_id) ON DELETE CASCADE,
  created_at   REAL NOT NULL,
  merged_model BLOB
) STRICT;

CREATE TABLE object_members (
  observation_id INTEGER PRIMARY KEY REFERENCES observations (observation_id) ON DELETE CASCADE,
  object_id      INTEGER NOT NULL REFERENCES objects (object_id) ON DELETE CASCADE
) STRICT;

-- Edges of the similarity graph between observations (thesis 6.3.3).
CREATE TABLE similarity_edges (
  from_observation INTEGER NOT NULL REFERENCES observations (observation_id) ON DELETE CASCADE,
  to_observation   INTEGER NOT NULL REFERENCES observations (observation_id) ON DELETE CASCADE,
  similarity       TEXT NOT NULL,
  weight           REAL NOT NULL,
  PRIMARY KEY (from_observation, to_observation, similarity)
) STRICT;

-- Names people gave to learned objects.
CREATE TABLE labels (
  object_id   INTEGER PRIMARY KEY REFERENCES objects (object_id) ON DELETE CASCADE,
  label       TEXT NOT NULL,
  labelled_at REAL NOT NULL
) STRICT;

-- Where and when an object was seen.
CREATE TABLE sightings (
  sighting_id    INTEGER PRIMARY KEY,
  object_id      INTEGER NOT NULL REFERENCES objects (object_id) ON DELETE CASCADE,
  observation_id INTEGER REFERENCES observations (observation_id) ON DELETE SET NULL,
  session_id     TEXT NOT NULL DEFAULT '',
  x              REAL NOT NULL,
  y              REAL NOT NULL,
  seen_at        REAL NOT NULL,
  confidence     REAL NOT NULL
) STRICT;
)sql";

// Indexes for the look-ups the object memory makes by site and time, and for the
// foreign keys that ON DELETE CASCADE walks (without them a site delete scans tables).
constexpr absl::string_view kSchemaV2 = R"sql(
CREATE INDEX observations_by_site ON observations (site_id, ended_at);
CREATE INDEX objects_by_site ON objects (site_id);
CREATE INDEX object_members_by_object ON object_members (object_id);
CREATE INDEX similarity_edges_by_target ON similarity_edges (to_observation);
CREATE INDEX sightings_by_object ON sightings (object_id, seen_at);
CREATE INDEX sightings_by_observation ON sightings (observation_id);
CREATE INDEX labels_by_label ON labels (label);
)sql";

// The learner's memory (thesis 6.3.3) in the v1 tables: each observation row is a model
// of the per-site memory, each object row a cluster, with the learner's own ids, and the
// ids it continues from.
constexpr absl::string_view kSchemaV3 = R"sql(
ALTER TABLE observations ADD COLUMN model_id INTEGER;
ALTER TABLE observations ADD COLUMN length REAL NOT NULL DEFAULT 0;
CREATE UNIQUE INDEX observations_by_model ON observations (site_id, model_id);
ALTER TABLE objects ADD COLUMN cluster_id INTEGER;
CREATE UNIQUE INDEX objects_by_cluster ON objects (site_id, cluster_id);
CREATE TABLE learner_state (
  site_id         TEXT PRIMARY KEY REFERENCES sites (site_id) ON DELETE CASCADE,
  clusterer       TEXT NOT NULL,
  next_model_id   INTEGER NOT NULL,
  next_cluster_id INTEGER NOT NULL
) STRICT;
)sql";

// Objects apart from the learner's clusters. The learner renumbers, cuts and drops
// clusters as it learns; an object (what people name and ask about) is kept under its own
// id, owns models rather than clusters, and keeps its name, lineage and sightings whatever
// the learner does (core/memory/object_memory.h). The v1 objects table was the
// learner's clusters: it becomes `clusters`, and the v1 labels and sightings, keyed by
// cluster and never written, are replaced. Each existing cluster becomes one object that
// owns its models.
constexpr absl::string_view kSchemaV4 = R"sql(
ALTER TABLE objects RENAME TO clusters;
ALTER TABLE clusters RENAME COLUMN object_id TO cluster_row;
ALTER TABLE object_members RENAME TO cluster_members;
ALTER TABLE cluster_members RENAME COLUMN object_id TO cluster_row;
DROP TABLE labels;
DROP TABLE sightings;

CREATE TABLE objects (
  site_id        TEXT NOT NULL REFERENCES sites (site_id) ON DELETE CASCADE,
  object_id      INTEGER NOT NULL,
  label          TEXT NOT NULL DEFAULT '',
  labelled_at    REAL NOT NULL DEFAULT 0,
  created_at     REAL NOT NULL,
  merged_into    INTEGER NOT NULL DEFAULT 0,  -- 0: alive; else the object it became part of
  split_from     INTEGER NOT NULL DEFAULT 0,
  sighting_count INTEGER NOT NULL DEFAULT 0,
  has_last       INTEGER NOT NULL DEFAULT 0,  -- 1: last_* hold where it was last seen
  last_x         REAL NOT NULL DEFAULT 0,
  last_y         REAL NOT NULL DEFAULT 0,
  last_seen      REAL NOT NULL DEFAULT 0,
  last_robot_time REAL NOT NULL DEFAULT 0,
  last_session   TEXT NOT NULL DEFAULT '',
  PRIMARY KEY (site_id, object_id)
) STRICT;
CREATE INDEX objects_by_label ON objects (site_id, label);

-- Which object each of the learner's models belongs to.
CREATE TABLE object_models (
  site_id   TEXT NOT NULL,
  model_id  INTEGER NOT NULL,
  object_id INTEGER NOT NULL,
  PRIMARY KEY (site_id, model_id),
  FOREIGN KEY (site_id, object_id) REFERENCES objects (site_id, object_id) ON DELETE CASCADE
) STRICT;
CREATE INDEX object_models_by_object ON object_models (site_id, object_id);

-- Where an object usually is: its sightings grouped by place.
CREATE TABLE object_places (
  site_id   TEXT NOT NULL,
  object_id INTEGER NOT NULL,
  place     INTEGER NOT NULL,
  x         REAL NOT NULL,
  y         REAL NOT NULL,
  count     INTEGER NOT NULL,
  last_seen REAL NOT NULL,
  PRIMARY KEY (site_id, object_id, place),
  FOREIGN KEY (site_id, object_id) REFERENCES objects (site_id, object_id) ON DELETE CASCADE
) STRICT;

-- Every learned observation of an object: where (map frame) and when.
CREATE TABLE sightings (
  sighting_id INTEGER PRIMARY KEY,
  site_id     TEXT NOT NULL,
  object_id   INTEGER NOT NULL,
  session_id  TEXT NOT NULL,
  track_id    INTEGER NOT NULL,
  x           REAL NOT NULL,
  y           REAL NOT NULL,
  robot_time  REAL NOT NULL,
  seen_at     REAL NOT NULL,
  score       REAL NOT NULL,
  moved       INTEGER NOT NULL,
  FOREIGN KEY (site_id, object_id) REFERENCES objects (site_id, object_id) ON DELETE CASCADE
) STRICT;
CREATE INDEX sightings_by_object ON sightings (site_id, object_id, seen_at);

CREATE TABLE object_state (
  site_id        TEXT PRIMARY KEY REFERENCES sites (site_id) ON DELETE CASCADE,
  next_object_id INTEGER NOT NULL
) STRICT;

INSERT INTO objects (site_id, object_id, created_at)
  SELECT site_id, cluster_id, created_at FROM clusters WHERE cluster_id IS NOT NULL;
INSERT INTO object_models (site_id, model_id, object_id)
  SELECT c.site_id, o.model_id, c.cluster_id FROM cluster_members m
  JOIN clusters c ON c.cluster_row = m.cluster_row
  JOIN observations o ON o.observation_id = m.observation_id
  WHERE c.cluster_id IS NOT NULL AND o.model_id IS NOT NULL;
INSERT INTO object_state (site_id, next_object_id)
  SELECT site_id, max(cluster_id) + 1 FROM clusters WHERE cluster_id IS NOT NULL GROUP BY site_id;
)sql";

// Databases from before this step did not store which session defined a site's map: it is
// the one that began first (the first session on an empty map defines it).
constexpr absl::string_view kSchemaV5 = R"sql(
ALTER TABLE sessions ADD COLUMN defines_map_frame INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sessions ADD COLUMN placed INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sessions ADD COLUMN map_from_odom_x REAL NOT NULL DEFAULT 0;
ALTER TABLE sessions ADD COLUMN map_from_odom_y REAL NOT NULL DEFAULT 0;
ALTER TABLE sessions ADD COLUMN map_from_odom_theta REAL NOT NULL DEFAULT 0;
UPDATE sessions SET defines_map_frame = 1
  WHERE rowid IN (SELECT (SELECT s.rowid FROM sessions s WHERE s.site_id = f.site_id
                          ORDER BY s.started_at, s.session_id LIMIT 1)
                  FROM (SELECT DISTINCT site_id FROM sessions) f);
)sql";

// Which objects scans found gone from their places, and which move on their own, were
// kept in memory only: a restart took every object to be where it was last seen.
constexpr absl::string_view kSchemaV6 = R"sql(
ALTER TABLE objects ADD COLUMN seen_gone_at REAL NOT NULL DEFAULT 0;  -- 0: not known to be gone
ALTER TABLE objects ADD COLUMN moves_on_its_own INTEGER NOT NULL DEFAULT 0;
)sql";

// Which sides of a thing the robot has seen it from where it stands (view_coverage.h), so
// that looking again (SuggestLooks) knows after a restart what is left to see.
constexpr absl::string_view kSchemaV7 = R"sql(
ALTER TABLE objects ADD COLUMN seen_from INTEGER NOT NULL DEFAULT 0;  -- a bit per sector of bearings
)sql";

// Refining with hindsight (core/memory/refinement.h) weighs where and when each
// observation was made, takes union models apart into the observations they were made of,
// and holds apart objects found to be two things.
constexpr absl::string_view kSchemaV8 = R"sql(
ALTER TABLE observations ADD COLUMN placed INTEGER NOT NULL DEFAULT 0;  -- 1: x, y hold its footprint
ALTER TABLE observations ADD COLUMN x REAL NOT NULL DEFAULT 0;
ALTER TABLE observations ADD COLUMN y REAL NOT NULL DEFAULT 0;
ALTER TABLE observations ADD COLUMN learned_at REAL NOT NULL DEFAULT 0;
ALTER TABLE observations ADD COLUMN seen_from INTEGER NOT NULL DEFAULT 0;
-- A union model's parts: each observation as it was learned.
CREATE TABLE model_parts (
  observation_id INTEGER NOT NULL REFERENCES observations (observation_id) ON DELETE CASCADE,
  part           INTEGER NOT NULL,
  session_id     TEXT NOT NULL,
  track_id       INTEGER NOT NULL,
  started_at     REAL NOT NULL,
  ended_at       REAL NOT NULL,
  length         REAL NOT NULL,
  placed         INTEGER NOT NULL,
  x              REAL NOT NULL,
  y              REAL NOT NULL,
  learned_at     REAL NOT NULL,
  seen_from      INTEGER NOT NULL,
  model          BLOB NOT NULL,
  PRIMARY KEY (observation_id, part)
) STRICT;
CREATE TABLE objects_apart (
  site_id TEXT NOT NULL REFERENCES sites (site_id) ON DELETE CASCADE,
  first   INTEGER NOT NULL,
  second  INTEGER NOT NULL,
  PRIMARY KEY (site_id, first, second)
) STRICT;
)sql";

// People are not objects (issue 27, item 5): sightings of things that move on their own
// per square of the map and hour (core/memory/people_counts.h).
constexpr absl::string_view kSchemaV9 = R"sql(
CREATE TABLE people_seen (
  site_id   TEXT NOT NULL REFERENCES sites (site_id) ON DELETE CASCADE,
  hour      INTEGER NOT NULL,  -- hours since the Unix epoch, server clock
  cell_x    INTEGER NOT NULL,  -- floor(map x / cell size), and y
  cell_y    INTEGER NOT NULL,
  sightings INTEGER NOT NULL,
  PRIMARY KEY (site_id, hour, cell_x, cell_y)
) STRICT;
)sql";

// One file per site (issue 28, item 3): a data directory's catalogue is a semap database
// whose `sites` rows list the sites its directory holds, and which records the
// single-file databases imported into it, so that an import is never repeated.
constexpr absl::string_view kSchemaV10 = R"sql(
CREATE TABLE imports (
  source      TEXT PRIMARY KEY,  -- the imported file's absolute path
  imported_at REAL NOT NULL,
  sites       INTEGER NOT NULL,
  rows        INTEGER NOT NULL   -- every row copied, over all tables
) STRICT;
)sql";

// A server killed with tracks open lost them (issue 28, item 5): each session keeps the
// first frame of its oldest open track, from which a resuming robot sends its frames again.
// (The grid's return counts are stored too, as map_tiles rows of layer 'return_counts'
// whose `cells` hold uint16 counts: MapTileRepository; no schema change.)
constexpr absl::string_view kSchemaV11 = R"sql(
ALTER TABLE sessions ADD COLUMN replay_from INTEGER NOT NULL DEFAULT 0;  -- 0: unknown, nothing to replay
ALTER TABLE sessions ADD COLUMN tracking INTEGER NOT NULL DEFAULT 0;  -- 1: its last frame was placed
)sql";

// Where a camera saw a thing stand (core/geometry/standing.h; storage/standing_columns.h):
// support -1 is not known, as for everything stored before.
constexpr absl::string_view kSchemaV12 = R"sql(
ALTER TABLE sightings ADD COLUMN support INTEGER NOT NULL DEFAULT -1;
ALTER TABLE sightings ADD COLUMN support_m REAL NOT NULL DEFAULT 0;
ALTER TABLE sightings ADD COLUMN bottom_m REAL NOT NULL DEFAULT 0;
ALTER TABLE sightings ADD COLUMN top_m REAL NOT NULL DEFAULT 0;
ALTER TABLE objects ADD COLUMN last_support INTEGER NOT NULL DEFAULT -1;
ALTER TABLE objects ADD COLUMN last_support_m REAL NOT NULL DEFAULT 0;
ALTER TABLE objects ADD COLUMN last_bottom_m REAL NOT NULL DEFAULT 0;
ALTER TABLE objects ADD COLUMN last_top_m REAL NOT NULL DEFAULT 0;
ALTER TABLE observations ADD COLUMN support INTEGER NOT NULL DEFAULT -1;
ALTER TABLE observations ADD COLUMN support_m REAL NOT NULL DEFAULT 0;
ALTER TABLE observations ADD COLUMN bottom_m REAL NOT NULL DEFAULT 0;
ALTER TABLE observations ADD COLUMN top_m REAL NOT NULL DEFAULT 0;
ALTER TABLE model_parts ADD COLUMN support INTEGER NOT NULL DEFAULT -1;
ALTER TABLE model_parts ADD COLUMN support_m REAL NOT NULL DEFAULT 0;
ALTER TABLE model_parts ADD COLUMN bottom_m REAL NOT NULL DEFAULT 0;
ALTER TABLE model_parts ADD COLUMN top_m REAL NOT NULL DEFAULT 0;
)sql";

}  // namespace

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

const std::vector<Migration>& AllMigrations() {
  static const std::vector<Migration> kMigrations = {
      {1, "sites, sessions, map tiles, dictionaries, observations, objects, labels, sightings",
       kSchemaV1},
      {2, "indexes for per-site look-ups and cascading deletes", kSchemaV2},
      {3, "the learner's model and cluster ids, and where it continues from", kSchemaV3},
      {4, "objects apart from the learner's clusters: labels, lineage, models, places, sightings", kSchemaV4},
      {5, "what placing a session's next frame needs: its role and last placement", kSchemaV5},
      {6, "objects seen gone from their places, and objects that move on their own", kSchemaV6},
      {7, "the sides each object has been seen from where it stands", kSchemaV7},
      {8, "where each observation was made, union models' parts, objects held apart", kSchemaV8},
      {9, "sightings of people per square of the map and hour", kSchemaV9},
      {10, "a data directory's catalogue: the single-file databases imported into it", kSchemaV10},
      {11, "the first frame of each session's oldest open track, to replay after a crash, and whether it was tracking",
       kSchemaV11},
      {12, "where a camera saw each thing stand: its heights and support (the floor, a table)", kSchemaV12},
  };
  return kMigrations;
}

int64_t LatestSchemaVersion() { return AllMigrations().back().version; }

absl::StatusOr<int64_t> SchemaVersion(Database& db) {
  int64_t version = 0;
  absl::Status status = db.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> exists =
        db.Prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'");
    if (!exists.ok()) return exists.status();
    if (absl::StatusOr<bool> row = exists->Step(); !row.ok()) return row.status();
    if (exists->ColumnInt(0) == 0) return absl::OkStatus();
    absl::StatusOr<Statement> max = db.Prepare("SELECT coalesce(max(version), 0) FROM schema_version");
    if (!max.ok()) return max.status();
    if (absl::StatusOr<bool> row = max->Step(); !row.ok()) return row.status();
    version = max->ColumnInt(0);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return version;
}

absl::Status Migrate(Database& db, std::optional<int64_t> target) {
  const int64_t goal = target.value_or(LatestSchemaVersion());
  absl::StatusOr<int64_t> current = SchemaVersion(db);
  if (!current.ok()) return current.status();
  if (*current > LatestSchemaVersion()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the database has schema version ", *current, " but this build knows only up to ",
                     LatestSchemaVersion(), "; use a newer semap"));
  }
  for (const Migration& step : AllMigrations()) {
    if (step.version <= *current || step.version > goal) continue;
    absl::Status applied = db.WriteTransaction([&]() -> absl::Status {
      if (absl::Status s = db.Execute(
              "CREATE TABLE IF NOT EXISTS schema_version (version INTEGER PRIMARY KEY, "
              "description TEXT NOT NULL, applied_at REAL NOT NULL) STRICT");
          !s.ok()) {
        return s;
      }
      if (absl::Status s = db.Execute(step.sql); !s.ok()) return s;
      absl::StatusOr<Statement> record =
          db.Prepare("INSERT INTO schema_version (version, description, applied_at) VALUES (?, ?, ?)");
      if (!record.ok()) return record.status();
      return record->Bind(1, step.version).Bind(2, step.description).Bind(3, UnixNow()).Run();
    });
    if (!applied.ok()) {
      return absl::Status(applied.code(), absl::StrCat("migrating the schema to version ", step.version,
                                                       ": ", applied.message()));
    }
  }
  return absl::OkStatus();
}

}  // namespace semap::storage
