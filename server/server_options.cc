#include "server/server_options.h"

#include "client/address.h"

#include <charconv>
#include <fstream>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "flags/flag_set.h"

namespace semap::server {
namespace {

const flags::FlagSet& ServerFlags();

// Farther than this, "where an object was seen" would be most of a room.
constexpr double kMaxNearDistanceM = 5.0;
constexpr int kMaxGoneScans = 1000;
// A map side beyond this would need a distance field of tens of gigabytes.
constexpr double kMaxMapSideM = 2000.0;
// Each stream holds its connection's memory and one frame in hand (up to max-message-mb).
constexpr int kMaxStreamsLimit = 4096;
// Beyond this many threads a 2-to-64-core server only switches between them.
constexpr int kMaxWorkers = 256;
// A day of silence is as good as never ending a call for it.
constexpr double kMaxIdleS = 24 * 3600.0;
constexpr double kMinIdleS = 0.1;
// A terabyte of maps is more than any one server holds.
constexpr int kMaxMemoryBudgetMb = 1 << 20;
// A session's record is a row; a million of them is a second to load.
constexpr int kMaxSessionsPerSite = 1000000;
// Under an hour would forget a robot that paused for lunch; ten years is for ever.
constexpr double kMinSessionAgeDays = 1.0 / 24, kMaxSessionAgeDays = 3650.0;
// A map smaller than a room, or a laser that maps less than a metre, is a typo.
constexpr double kMinMapSideM = 10.0;
constexpr double kMinMappingRangeM = 1.0;
// No laser reaches further.
constexpr double kMaxMappingRangeM = 1000.0;
// A Kinect gives 30 frames a second; at 35 ms a frame the worker keeps up with no more.
constexpr double kMaxRgbdRateHz = 30.0;
// Routes round things planned for a robot: no robot is wider than a few metres, and a
// square round it wider than 100 m would pass FreeSpace's 4 M cells at 5 cm.
constexpr double kMinLookClearanceM = 0.05, kMaxLookClearanceM = 3.0;
constexpr double kMinLookRadiusM = 0.3, kMaxLookRadiusM = 10.0;
constexpr double kMinLookReachM = 2.0, kMaxLookReachM = 50.0;
// Refining: a week idle is as good as never; two observations of one session are
// "apart" no nearer than a track's footprint wanders, and no farther than a building.
constexpr double kMaxRefineIdleS = 7 * 24 * 3600.0;
constexpr double kMinRefineApartM = 0.5, kMaxRefineApartM = 100.0;
// 64 Mi cells: an answer of 64 MB raw, about what gRPC can carry.
constexpr int kMaxMapCellsLimit = 64 << 20;

absl::Status SetInt(const std::string& key, const std::string& value, int min, int max, int& out) {
  int parsed = 0;
  auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
  if (error != std::errc() || end != value.data() + value.size() || parsed < min || parsed > max) {
    return absl::InvalidArgumentError(
        absl::StrCat(key, " is '", value, "'; it must be a whole number from ", min, " to ", max));
  }
  out = parsed;
  return absl::OkStatus();
}

absl::Status SetFraction(const std::string& key, const std::string& value, double& out) {
  double parsed = 0;
  if (!absl::SimpleAtod(value, &parsed) || !(parsed >= 0.0 && parsed <= 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat(key, " is '", value, "'; it must be a number from 0 to 1"));
  }
  out = parsed;
  return absl::OkStatus();
}

// A ratio of two likenesses, from 1 (any lead) to kMaxLikenessRatio.
constexpr double kMaxLikenessRatio = 100.0;
absl::Status SetRatio(const std::string& key, const std::string& value, double& out) {
  double parsed = 0;
  if (!absl::SimpleAtod(value, &parsed) || !(parsed >= 1.0 && parsed <= kMaxLikenessRatio)) {
    return absl::InvalidArgumentError(
        absl::StrCat(key, " is '", value, "'; it must be a number from 1 to ", kMaxLikenessRatio));
  }
  out = parsed;
  return absl::OkStatus();
}

// A number from min to max; `what` says what kind ("a distance in metres").
absl::Status SetNumber(const std::string& key, const std::string& value, double min, double max,
                       absl::string_view what, double& out) {
  double parsed = 0;
  if (!absl::SimpleAtod(value, &parsed) || !(parsed >= min && parsed <= max)) {
    return absl::InvalidArgumentError(absl::StrCat(key, " is '", value, "'; it must be ", what, " from ", min, " to ", max));
  }
  out = parsed;
  return absl::OkStatus();
}

absl::Status SetMetres(const std::string& key, const std::string& value, double max, double& out,
                       double min = 0.0) {
  return SetNumber(key, value, min, max, "a distance in metres", out);
}

// The options of how much the server takes on at once; NOT_FOUND for any other key.
absl::Status ApplyLoadOption(const std::string& key, const std::string& value, ServerOptions& options) {
  if (key == "max-streams") return SetInt(key, value, 1, kMaxStreamsLimit, options.max_streams);
  if (key == "max-watchers") return SetInt(key, value, 1, kMaxStreamsLimit, options.max_watchers);
  if (key == "watch-queue") return SetInt(key, value, 1, 1000000, options.watch_queue);
  if (key == "workers") return SetInt(key, value, 0, kMaxWorkers, options.workers);
  if (key == "site-queue") return SetInt(key, value, 1, kMaxStreamsLimit, options.site_queue);
  if (key == "memory-budget-mb") return SetInt(key, value, 0, kMaxMemoryBudgetMb, options.memory_budget_mb);
  if (key == "max-sessions-per-site") return SetInt(key, value, 1, kMaxSessionsPerSite, options.max_sessions_per_site);
  if (key == "session-max-age-days") {
    return SetNumber(key, value, kMinSessionAgeDays, kMaxSessionAgeDays, "a number of days", options.session_max_age_days);
  }
  if (key == "stream-idle-s") {
    return SetNumber(key, value, kMinIdleS, kMaxIdleS, "a number of seconds", options.stream_idle_s);
  }
  if (key == "yield-silent-s") {
    return SetNumber(key, value, kMinIdleS, kMaxIdleS, "a number of seconds", options.yield_silent_s);
  }
  return absl::NotFoundError(key);
}

absl::Status Apply(const std::string& key, const std::string& value, ServerOptions& options) {
  if (key == "data-dir") {
    if (value.empty()) return absl::InvalidArgumentError("data-dir must not be empty");
    options.data_dir = value;
  } else if (key == "db") {
    if (value.empty()) return absl::InvalidArgumentError("db must not be empty");
    options.import_db = value;
  } else if (key == "sync") {
    if (value != "full" && value != "normal") {
      return absl::InvalidArgumentError(absl::StrCat("sync is '", value, "'; it must be full or normal"));
    }
    options.sync_every_commit = value == "full";
  } else if (key == "listen") {
    if (value.find(':') == std::string::npos) {
      return absl::InvalidArgumentError(absl::StrCat("listen is '", value, "'; it must be host:port"));
    }
    options.listen = value;
  } else if (key == "ready-file") {
    options.ready_file = value;
  } else if (key == "flush-every") {
    return SetInt(key, value, 1, 100000, options.flush_every_frames);
  } else if (key == "shutdown-grace-ms") {
    return SetInt(key, value, 0, 600000, options.shutdown_grace_ms);
  } else if (key == "max-message-mb") {
    return SetInt(key, value, 1, 1024, options.max_message_mb);
  } else if (absl::Status load = ApplyLoadOption(key, value, options); !absl::IsNotFound(load)) {
    return load;
  } else if (key == "learner") {
    if (value == "graph") {
      options.learner = GraphClusterer::Options{};
    } else if (value == "graph-consolidating") {
      options.learner = GraphClusterer::Options::Consolidating();
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat("learner is '", value, "'; it must be graph or graph-consolidating"));
    }
  } else if (key == "object-join-similarity") {
    return SetFraction(key, value, options.objects.join_min_similarity);
  } else if (key == "object-merge-similarity") {
    return SetFraction(key, value, options.objects.merge_min_similarity);
  } else if (key == "object-join-likeness") {
    return SetFraction(key, value, options.objects.join.join_likeness);
  } else if (key == "object-join-likeness-near") {
    return SetFraction(key, value, options.objects.join.join_likeness_near);
  } else if (key == "object-gone-scans") {
    return SetInt(key, value, 0, kMaxGoneScans, options.objects.absence.scans_to_miss);
  } else if (key == "object-join-likeness-gone") {
    return SetFraction(key, value, options.objects.join.join_likeness_missing);
  } else if (key == "object-gone-ahead-likeness") {
    return SetFraction(key, value, options.objects.join.gone_ahead_likeness);
  } else if (key == "object-gone-ahead-ratio") {
    return SetRatio(key, value, options.objects.join.gone_ahead_ratio);
  } else if (key == "match-map-session") {
    if (value != "on" && value != "off") {
      return absl::InvalidArgumentError(absl::StrCat("match-map-session is '", value, "'; it must be on or off"));
    }
    options.match_defining_scans = value == "on";
  } else if (key == "rgbd-rate") {
    double parsed = 0;
    if (!absl::SimpleAtod(value, &parsed) || !(parsed >= 0.0 && parsed <= kMaxRgbdRateHz)) {
      return absl::InvalidArgumentError(
          absl::StrCat("rgbd-rate is '", value, "'; it must be frames per second from 0 to ", kMaxRgbdRateHz));
    }
    options.rgbd_rate_hz = parsed;
  } else if (key == "rgbd-when-busy") {
    if (value != "drop" && value != "wait") {
      return absl::InvalidArgumentError(absl::StrCat("rgbd-when-busy is '", value, "'; it must be drop or wait"));
    }
    options.rgbd_wait_when_busy = value == "wait";
  } else if (key == "object-near-distance") {
    return SetMetres(key, value, kMaxNearDistanceM, options.objects.near_distance_m);
  } else if (key == "look-clearance") {
    return SetMetres(key, value, kMaxLookClearanceM, options.looks.free_space.clearance_m, kMinLookClearanceM);
  } else if (key == "look-radius") {
    return SetMetres(key, value, kMaxLookRadiusM, options.looks.look_radius_m, kMinLookRadiusM);
  } else if (key == "look-reach") {
    return SetMetres(key, value, kMaxLookReachM, options.looks.reach_m, kMinLookReachM);
  } else if (key == "refine-idle") {
    return SetNumber(key, value, 0.0, kMaxRefineIdleS, "a number of seconds", options.refine_idle_s);
  } else if (key == "refine-apart") {
    return SetMetres(key, value, kMaxRefineApartM, options.refine.apart_m, kMinRefineApartM);
  } else if (key == "refine-join-likeness") {
    return SetFraction(key, value, options.refine.join_likeness);
  } else if (key == "refine-join-ratio") {
    return SetRatio(key, value, options.refine.join_ratio);
  } else if (key == "tls-cert") {
    options.tls_cert = value;
  } else if (key == "tls-key") {
    options.tls_key = value;
  } else if (key == "tokens") {
    options.tokens_file = value;
  } else if (key == "allow-insecure-remote" || key == "reflection") {
    if (value != "on" && value != "off") {
      return absl::InvalidArgumentError(absl::StrCat(key, " is '", value, "'; it must be on or off"));
    }
    (key == "reflection" ? options.reflection : options.allow_insecure_remote) = value == "on";
  } else if (key == "max-map-side") {
    return SetMetres(key, value, kMaxMapSideM, options.max_map_side_m, kMinMapSideM);
  } else if (key == "mapping-range") {
    return SetMetres(key, value, kMaxMappingRangeM, options.mapping_range_m, kMinMappingRangeM);
  } else if (key == "max-map-cells") {
    int cells = 0;
    if (absl::Status s = SetInt(key, value, 1, kMaxMapCellsLimit, cells); !s.ok()) return s;
    options.max_map_cells = static_cast<uint64_t>(cells);
  } else {
    // Unknown keys are refused before this (ServerFlags); a declared one lands here only if
    // it was given no setter.
    return absl::InternalError(absl::StrCat("option '", key, "' is declared but not set by semap-server"));
  }
  return absl::OkStatus();
}

absl::Status ReadConfig(const std::string& path, ServerOptions& options) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("config file ", path, " cannot be read"));
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::string text = line.substr(0, line.find('#'));
    absl::StripAsciiWhitespace(&text);
    if (text.empty()) continue;
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ":", number, ": expected 'key = value', got '", text, "'"));
    }
    std::string key = text.substr(0, eq), value = text.substr(eq + 1);
    absl::StripAsciiWhitespace(&key);
    absl::StripAsciiWhitespace(&value);
    if (!ServerFlags().Knows(key) || ServerFlags().IsSwitch(key) || key == "config") {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": unknown option '", key, "' (see --help)"));
    }
    if (absl::Status s = Apply(key, value, options); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": ", s.message()));
    }
  }
  return absl::OkStatus();
}



const flags::FlagSet& ServerFlags() {
  static const flags::FlagSet* const kFlags = [] {
    auto* f = new flags::FlagSet(
        "usage: semap-server [options]\n\n"
        "Serves the semap v1 API (Ingest, Maps, Objects, grpc.health.v1, and reflection unless\n"
        "--reflection off) over gRPC,\n"
        "keeping each site in an SQLite file of its own under --data-dir.\n");
    const ServerOptions d;
    const auto number = [](auto v) { return absl::StrCat(v); };
    f->Section("options")
        .Add({"data-dir", "DIR", "where the sites are kept: DIR/sites/SITE.semap, one SQLite\n"
                                 "file per site, and DIR/catalogue.semap; created if missing", d.data_dir})
        .Add({"sync", "full|normal", "full: every store is on the disk before it is acknowledged\n"
                                     "durable (survives a power loss); normal: it survives a\n"
                                     "crash of the server, but the last stores may be lost\n"
                                     "with the machine's power (no fsync a commit)", "full"})
        .Add({"db", "FILE", "a database of an earlier semap (every site in one file):\n"
                            "its sites are copied into --data-dir on the first start,\n"
                            "and FILE is left as it was", ""})
        .Add({"listen", "HOST:PORT", "address to serve on; port 0 = any free one", d.listen})
        .Add({"config", "FILE", "read options from FILE (\"key = value\" lines, keys as the\n"
                                "flags without dashes); command-line flags override it", ""})
        .Add({"ready-file", "PATH", "once serving, write the bound address to PATH", ""})
        .Add({"flush-every", "N", "store a site once one of its sessions has sent N frames since the last store",
              number(d.flush_every_frames)})
        .Add({"shutdown-grace-ms", "MS", "on SIGINT/SIGTERM, time open streams get", number(d.shutdown_grace_ms)})
        .Add({"max-message-mb", "MB", "largest frame accepted", number(d.max_message_mb)})
        .Section("load (docs/reliability.md)")
        .Add({"max-streams", "N", "robots' StreamFrames calls served at once; more are\n"
                                  "refused (RESOURCE_EXHAUSTED)", number(d.max_streams)})
        .Add({"max-watchers", "N", "WatchEvents calls served at once; more are refused", number(d.max_watchers)})
        .Add({"stream-idle-s", "S", "a stream whose robot sends no frame for S seconds is ended\n"
                                    "(UNAVAILABLE); a stream or watcher that reads nothing it\n"
                                    "is sent for S seconds is cancelled", number(d.stream_idle_s)})
        .Add({"yield-silent-s", "S", "when all streams (or watchers) are taken, the one silent\n"
                                     "longest, if for S seconds, is ended for a newcomer",
              number(d.yield_silent_s)})
        .Add({"workers", "N", "threads that process frames, camera frames and stream ends\n"
                              "for every site (0: one per core)", number(d.workers)})
        .Add({"site-queue", "N", "frames a site holds waiting; a stream bringing one more\n"
                                 "is ended (RESOURCE_EXHAUSTED)", number(d.site_queue)})
        .Add({"watch-queue", "N", "object events a WatchEvents caller may fall behind\n"
                                  "before it is ended (RESOURCE_EXHAUSTED)", number(d.watch_queue)})
        .Add({"memory-budget-mb", "MB", "the loaded sites' maps (grids and distance fields) may\n"
                                        "take this much; beyond it the least recently used sites\n"
                                        "are stored and released (0: no budget)", number(d.memory_budget_mb)})
        .Add({"session-max-age-days", "D", "a session last fed D days ago is forgotten (its robot\n"
                                           "can no longer resume it)", number(d.session_max_age_days)})
        .Add({"max-sessions-per-site", "N", "a site remembers at most N sessions; the least recently\n"
                                            "fed are forgotten first", number(d.max_sessions_per_site)})
        .Section("learning")
        .Add({"learner", "NAME", "the object learner of new sites: graph (thesis 6.3.3 as\n"
                                 "written) or graph-consolidating (unites similar models of\n"
                                 "a full cluster); a site goes on with the learner it was\n"
                                 "learned with", "graph"})
        .Add({"object-join-similarity", "F", "the link (learner's edge weight) a new observation\n"
                                             "needs to an object's observation to join it",
              number(d.objects.join_min_similarity)})
        .Add({"object-merge-similarity", "F", "the link that merges two objects", number(d.objects.merge_min_similarity)})
        .Add({"object-join-likeness", "F", "how alike a new observation and an object seen elsewhere\n"
                                           "must be for it to join the object (shared words over the\n"
                                           "geometric mean of their sizes)", number(d.objects.join.join_likeness)})
        .Add({"object-join-likeness-near", "F", "...an object last or usually seen where it was",
              number(d.objects.join.join_likeness_near)})
        .Add({"object-join-likeness-gone", "F", "...for an object seen to be gone from its last place",
              number(d.objects.join.join_likeness_missing)})
        .Add({"object-gone-ahead-likeness", "F", "...or less, down to this, for an object seen gone that the\n"
                                                 "observation is most like, object-gone-ahead-ratio times\n"
                                                 "as alike as the next candidate (1: never)",
              number(d.objects.join.gone_ahead_likeness)})
        .Add({"object-gone-ahead-ratio", "R", "how many times as alike as the next candidate (1 to 100)",
              number(d.objects.join.gone_ahead_ratio)})
        .Add({"object-gone-scans", "N", "scans that must see through an object's last place before\n"
                                        "it counts as gone (0: never)",
              number(d.objects.absence.scans_to_miss)})
        .Add({"object-near-distance", "M", "how near (metres) an object's last or usual place a new\n"
                                           "observation must be for the lower likeness",
              number(d.objects.near_distance_m)})
        .Add({"look-clearance", "M", "SuggestLooks: how far routes keep from what the map holds\n"
                                     "occupied (the robot's radius and a margin)",
              number(d.looks.free_space.clearance_m)})
        .Add({"look-radius", "M", "SuggestLooks: how far from a thing's middle its route goes\n"
                                  "round (tried at this, then 0.3 m nearer and farther)",
              number(d.looks.look_radius_m)})
        .Add({"look-reach", "M", "SuggestLooks: routes and things within a square of this half\n"
                                 "side round the robot", number(d.looks.reach_m)})
        .Add({"refine-idle", "S", "refine a site's objects with hindsight once it has learned\n"
                                  "and had no frame for S seconds (0: only when asked,\n"
                                  "semap refine)", number(d.refine_idle_s)})
        .Add({"refine-apart", "M", "refining: one session's observations of an object farther\n"
                                   "apart than this are two things", number(d.refine.apart_m)})
        .Add({"refine-join-likeness", "F", "refining: how alike a thing that left its place and one\n"
                                           "that appeared after must be to be joined",
              number(d.refine.join_likeness)})
        .Add({"refine-join-ratio", "R", "...and how many times either's next choice (1 to 100)",
              number(d.refine.join_ratio)})
        .Add({"match-map-session", "on|off", "the session that defines a site's map matches each scan\n"
                                             "to the map built so far, correcting odometry that drifts;\n"
                                             "off trusts the poses sent (exact or SLAM-corrected\n"
                                             "odometry: on, a corridor's map shrinks)", "off"})
        .Add({"rgbd-rate", "HZ", "RGB-D frames segmented and described per session per\n"
                                 "second, on the workers (0: camera frames are ignored);\n"
                                 "frames beyond what they keep up with are dropped, never\n"
                                 "the laser's", number(d.rgbd_rate_hz)})
        .Add({"rgbd-when-busy", "drop|wait", "a camera frame that finds the workers' queue full:\n"
                                             "dropped, or described in its site's turn (the site's\n"
                                             "other frames and queries wait: replays, evaluations\n"
                                             "faster than real time). A frame without a laser scan\n"
                                             "always waits", "drop"})
        .Section("limits (docs/reliability.md)")
        .Add({"max-map-side", "M", "a site's map spans at most M metres along x and y; frames\n"
                                   "that would grow it further are rejected (OUT_OF_RANGE)",
              number(d.max_map_side_m)})
        .Add({"mapping-range", "M", "beams are mapped up to M metres; longer ones read as no\n"
                                    "return", number(d.mapping_range_m)})
        .Add({"max-map-cells", "N", "the most cells (pixels) a GetStaticMap answer holds; larger\n"
                                    "maps are read by region", number(d.max_map_cells)})
        .Section("security (docs/security.md)")
        .Add({"tls-cert", "PEM", "serve TLS with this certificate (chain) ...", ""})
        .Add({"tls-key", "PEM", "... and this private key; both or neither", ""})
        .Add({"tokens", "FILE", "per-call bearer tokens, \"ROLE TOKEN\" lines with ROLE agent,\n"
                                "planner, user or admin; none: every call is allowed", ""})
        .Add({"allow-insecure-remote", "on|off", "listen beyond loopback without TLS and tokens (refused\n"
                                                 "otherwise; warned about)", "off"})
        .Add({"reflection", "on|off", "serve gRPC server reflection (the API's description, for\n"
                                      "tools such as grpcurl); off hides it", "on"})
        .Add({"help", "", "show this text", ""});
    return f;
  }();
  return *kFlags;
}

}  // namespace

std::string ServerUsage() { return ServerFlags().Help(); }

bool IsLoopback(const std::string& listen) { return client::IsLoopbackAddress(listen); }

absl::StatusOr<ServerOptions> ParseServerOptions(const std::vector<std::string>& args) {
  ServerOptions options;
  absl::StatusOr<flags::ParsedFlags> parsed = ServerFlags().Parse(args);
  if (!parsed.ok()) return parsed.status();
  if (parsed->help) {
    options.help = true;
    return options;
  }
  if (!parsed->positional.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("unexpected argument '", parsed->positional[0], "' (see --help)"));
  }
  if (parsed->values.contains("config")) {
    if (absl::Status s = ReadConfig(parsed->values.at("config"), options); !s.ok()) return s;
  }
  for (const auto& [key, value] : parsed->values) {
    if (key == "config") continue;
    if (absl::Status s = Apply(key, value, options); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("--", s.message()));
    }
  }
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together: give both or neither");
  }
  return options;
}

}  // namespace semap::server
