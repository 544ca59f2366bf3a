#include "server/server_options.h"

#include <charconv>
#include <fstream>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"

namespace semap::server {
namespace {

// Farther than this, "where an object was seen" would be most of a room.
constexpr double kMaxNearDistanceM = 5.0;
// A map side beyond this would need a distance field of tens of gigabytes.
constexpr double kMaxMapSideM = 2000.0;
// Each stream holds a thread of the synchronous server.
constexpr int kMaxStreamsLimit = 4096;
// A map smaller than a room, or a laser that maps less than a metre, is a typo.
constexpr double kMinMapSideM = 10.0;
constexpr double kMinMappingRangeM = 1.0;
// No laser reaches further.
constexpr double kMaxMappingRangeM = 1000.0;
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

absl::Status SetMetres(const std::string& key, const std::string& value, double max, double& out,
                       double min = 0.0) {
  double parsed = 0;
  if (!absl::SimpleAtod(value, &parsed) || !(parsed >= min && parsed <= max)) {
    return absl::InvalidArgumentError(
        absl::StrCat(key, " is '", value, "'; it must be a distance in metres from ", min, " to ", max));
  }
  out = parsed;
  return absl::OkStatus();
}

absl::Status Apply(const std::string& key, const std::string& value, ServerOptions& options) {
  if (key == "db") {
    if (value.empty()) return absl::InvalidArgumentError("db must not be empty");
    options.db_path = value;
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
  } else if (key == "max-streams") {
    return SetInt(key, value, 1, kMaxStreamsLimit, options.max_streams);
  } else if (key == "watch-queue") {
    return SetInt(key, value, 1, 1000000, options.watch_queue);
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
    return SetFraction(key, value, options.objects.join_likeness);
  } else if (key == "object-join-likeness-near") {
    return SetFraction(key, value, options.objects.join_likeness_near);
  } else if (key == "match-map-session") {
    if (value != "on" && value != "off") {
      return absl::InvalidArgumentError(absl::StrCat("match-map-session is '", value, "'; it must be on or off"));
    }
    options.match_defining_scans = value == "on";
  } else if (key == "object-near-distance") {
    return SetMetres(key, value, kMaxNearDistanceM, options.objects.near_distance_m);
  } else if (key == "tls-cert") {
    options.tls_cert = value;
  } else if (key == "tls-key") {
    options.tls_key = value;
  } else if (key == "tokens") {
    options.tokens_file = value;
  } else if (key == "allow-insecure-remote") {
    if (value != "on" && value != "off") {
      return absl::InvalidArgumentError(absl::StrCat("allow-insecure-remote is '", value, "'; it must be on or off"));
    }
    options.allow_insecure_remote = value == "on";
  } else if (key == "max-map-side") {
    return SetMetres(key, value, kMaxMapSideM, options.max_map_side_m, kMinMapSideM);
  } else if (key == "mapping-range") {
    return SetMetres(key, value, kMaxMappingRangeM, options.mapping_range_m, kMinMappingRangeM);
  } else if (key == "max-map-cells") {
    int cells = 0;
    if (absl::Status s = SetInt(key, value, 1, kMaxMapCellsLimit, cells); !s.ok()) return s;
    options.max_map_cells = static_cast<uint64_t>(cells);
  } else {
    return absl::InvalidArgumentError(absl::StrCat("unknown option '", key, "' (see --help)"));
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
    if (absl::Status s = Apply(key, value, options); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": ", s.message()));
    }
  }
  return absl::OkStatus();
}

}  // namespace

std::string ServerUsage() {
  return R"(usage: semap-server [options]

Serves the semap v1 API (Ingest, Maps, Objects, grpc.health.v1, reflection) over gRPC,
keeping every site in one SQLite file.

options:
  --db PATH               SQLite database file, created if missing   [./semap.db]
  --listen HOST:PORT      address to serve on; port 0 = any free one  [127.0.0.1:50051]
  --config FILE           read options from FILE ("key = value" lines, keys as the
                          flags without dashes); command-line flags override it
  --ready-file PATH       once serving, write the bound address to PATH
  --flush-every N         store a site's map every N frames            [20]
  --shutdown-grace-ms MS  on SIGINT/SIGTERM, time open streams get     [2000]
  --max-message-mb MB     largest frame accepted                        [32]
  --max-streams N         StreamFrames and WatchEvents calls served at once;
                          more are refused (RESOURCE_EXHAUSTED)        [64]
  --watch-queue N         object events a WatchEvents caller may fall
                          behind before it is ended (RESOURCE_EXHAUSTED) [1024]
  --learner NAME          the object learner of new sites: graph (thesis 6.3.3
                          as written) or graph-consolidating (unites similar
                          models of a full cluster); a site goes on with the
                          learner it was learned with                  [graph]
  --object-join-similarity F   the link (learner's edge weight) a new observation
                          needs to an object's observation to join it         [0.1]
  --object-merge-similarity F  the link that merges two objects              [0.5]
  --object-join-likeness F     how alike a new observation and an object must be
                          for it to join the object (shared words over the
                          geometric mean of their sizes)                      [0.2]
  --object-join-likeness-near F  ...where the object was last or usually seen [0.05]
  --object-near-distance M  how near (metres) an object's last or usual place a
                          new observation must be for the lower likeness     [0.75]
  --match-map-session on|off  the session that defines a site's map matches each
                          scan to the map built so far, correcting odometry that
                          drifts; off trusts the poses sent (exact or SLAM-corrected
                          odometry: on, a corridor's map shrinks)            [off]
  --max-map-side M        a site's map spans at most M metres along x and y;
                          frames that would grow it further are rejected
                          (OUT_OF_RANGE)                                    [500]
  --mapping-range M       beams are mapped up to M metres; longer ones read
                          as no return                                      [100]
  --max-map-cells N       the most cells (pixels) a GetStaticMap answer holds;
                          larger maps are read by region     [16777216]
  --tls-cert PEM          serve TLS with this certificate (chain) ...
  --tls-key PEM           ... and this private key; both or neither
  --tokens FILE           per-call bearer tokens, "ROLE TOKEN" lines with ROLE
                          agent, planner, user or admin (docs/security.md);
                          none: every call is allowed
  --allow-insecure-remote on|off  listen beyond loopback without TLS and tokens
                          (refused otherwise; warned about)          [off]
  --help                  show this text
)";
}

bool IsLoopback(const std::string& listen) {
  const std::string host = listen.substr(0, listen.rfind(':'));
  return host == "localhost" || host == "[::1]" || host == "::1" || host.rfind("127.", 0) == 0;
}

absl::StatusOr<ServerOptions> ParseServerOptions(const std::vector<std::string>& args) {
  ServerOptions options;
  std::vector<std::pair<std::string, std::string>> flags;
  std::string config_path;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      options.help = true;
      return options;
    }
    if (arg.rfind("--", 0) != 0) {
      return absl::InvalidArgumentError(absl::StrCat("unexpected argument '", arg, "' (see --help)"));
    }
    std::string key = arg.substr(2), value;
    if (const std::size_t eq = key.find('='); eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      return absl::InvalidArgumentError(absl::StrCat("--", key, " needs a value"));
    }
    if (key == "config") {
      config_path = value;
    } else {
      flags.emplace_back(key, value);
    }
  }
  if (!config_path.empty()) {
    if (absl::Status s = ReadConfig(config_path, options); !s.ok()) return s;
  }
  for (const auto& [key, value] : flags) {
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
