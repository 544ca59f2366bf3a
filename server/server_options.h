#ifndef SEMAP_SERVER_SERVER_OPTIONS_H_
#define SEMAP_SERVER_SERVER_OPTIONS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/learning/graph_clusterer.h"
#include "core/mapping/static_map.h"
#include "core/memory/look_suggestions.h"
#include "core/memory/object_memory.h"
#include "core/memory/refinement.h"
#include "core/pipeline/site_pipeline.h"
#include "server/maps_service.h"

namespace semap::server {

struct ServerOptions {
  std::string data_dir = "./semap-data";    // one SQLite file per site, and a catalogue
  std::string import_db;                    // a single-file database of an earlier semap
  bool sync_every_commit = true;            // storage::Database::Options::sync_every_commit
  std::string listen = "127.0.0.1:50051";   // host:port; port 0 lets the OS choose
  std::string ready_file;                   // if set, the bound address is written here
  int flush_every_frames = 20;              // a session's frames between two stores of its site
  int shutdown_grace_ms = 2000;             // how long open streams get to finish
  int max_message_mb = 32;                  // largest accepted frame (an RGB-D VGA frame is 1.5)
  int watch_queue = 1024;                   // object events a watcher may fall behind
  int max_streams = 64;                     // robots' StreamFrames calls at once
  int max_watchers = 64;                    // WatchEvents calls at once
  double stream_idle_s = 30.0;              // a call whose peer is silent this long is ended
  double yield_silent_s = 5.0;              // ...or this long, when a newcomer finds all taken
  int workers = 0;                          // the work pool's threads; 0: one per core
  int site_queue = 32;                      // frames a site holds waiting
  int memory_budget_mb = 0;                 // SiteRegistry::Options::memory_budget_bytes; 0: none
  double session_max_age_days = SessionPruneOptions{}.max_age_s / (24 * 3600.0);
  int max_sessions_per_site = static_cast<int>(SessionPruneOptions{}.max_count);
  ObjectMemory::Options objects;            // how observations become objects
  GraphClusterer::Options learner;          // the object learner of new sites
  LookOptions looks;                        // what SuggestLooks plans for (the robot's size, its laser)
  RefineOptions refine;                     // refining with hindsight (core/memory/refinement.h)
  double refine_idle_s = 600.0;             // SiteRegistry::Options::refine_idle_s
  bool match_defining_scans = false;        // SitePipeline::Options::match_defining_scans
  double rgbd_rate_hz = SitePipeline::Options{}.rgbd_rate_hz;  // camera frames per session per second
  bool rgbd_wait_when_busy = false;  // --rgbd-when-busy wait
  double max_map_side_m = StaticMap::Options{}.max_side_m;
  double mapping_range_m = StaticMap::Options{}.mapping_range_m;
  uint64_t max_map_cells = MapsService::Options{}.max_response_cells;
  // Security (docs/security.md). TLS when both are set: PEM files.
  std::string tls_cert;
  std::string tls_key;
  std::string tokens_file;                  // "ROLE TOKEN" lines; none: every call allowed
  // A listen address other than loopback without TLS and tokens is refused unless this
  // is set (and then warned about).
  bool allow_insecure_remote = false;
  // gRPC server reflection: the API's description to anyone who may connect.
  bool reflection = true;
  bool help = false;
};

// Whether `listen` (host:port) only accepts connections from this machine.
bool IsLoopback(const std::string& listen);

// The usage text `--help` prints.
std::string ServerUsage();

// Parses the command line. `--config FILE` reads `key = value` lines (keys are the flag
// names without dashes, `#` starts a comment) first; flags on the command line override it.
// INVALID_ARGUMENT names the bad flag, key or value.
absl::StatusOr<ServerOptions> ParseServerOptions(const std::vector<std::string>& args);

}  // namespace semap::server

#endif  // SEMAP_SERVER_SERVER_OPTIONS_H_
