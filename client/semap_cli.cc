// semap: the command-line client of semap-server.

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/object_commands.h"
#include "client/semap_client.h"
#include "flags/flag_set.h"

namespace {

using semap::client::Fail;
using semap::client::PrintJson;

// Every flag of semap; --help is made from these.
const semap::flags::FlagSet& CliFlags() {
  static const semap::flags::FlagSet* const kFlags = [] {
    auto* f = new semap::flags::FlagSet(R"(usage: semap [--server HOST:PORT] [--json] COMMAND

commands:
  health                         is the server up and serving?
  maps                           list the sites (maps) with their size and sessions
  map create SITE [--name TEXT] [--resolution METRES]
                                 create an empty site (default resolution 0.05 m)
  map show SITE                  one site's metadata and sessions
  map export SITE FILE [--objects]
                                 write the static map: FILE.pgm (and FILE.yaml beside
                                 it, ROS map_server format) or FILE.png; --objects (PNG)
                                 draws the learned objects with their names
  map delete SITE                delete a site and everything it holds
  objects SITE [--labelled|--unlabelled] [--moving] [--near X Y R] [--since UNIXTIME]
                                 the objects the site has learned: id, name, where and
                                 when last seen (--near: within R m of X, Y, nearest first;
                                 --moving: people and other things that move on their
                                 own too, left out otherwise)
  object SITE ID                 one object: its usual places and newest sightings
  label SITE ID NAME             name an object ("trash bin"), or rename it; a name
                                 another object has merges the two
  label SITE ID --remove         remove its name
  where-is SITE NAME|ID          where it was last seen, then where it usually is, each
                                 with a confidence (a whole number is taken as an id)
  watch SITE                     print the site's object events as they are stored
  looks SITE [--from X Y] [--max N]
                                 the objects whose identity is least settled, why, and a
                                 route round each (map frame), chained from X, Y (default:
                                 the map's origin), for a robot to look again
  refine SITE                    refine the site's objects with hindsight now: split what
                                 was seen in two places in one session, join what moved
                                 (the server also does it once the site has been idle)
  questions SITE [--max N] [--pictures DIR]
                                 the questions whose answers would settle the most: is this
                                 the thing that one was, moved? what is this?
  answer SITE QUESTION same|different|NAME
                                 answer one (a person's word holds from then on)
  people SITE [--since UNIXTIME] sightings of people (things that move on their own) per
                                 4 m square and hour, the last day by default: people
                                 are counted, not listed as objects
)");
    f->Section("options")
        .Add({"server", "HOST:PORT", "the server; default $SEMAP_SERVER, else 127.0.0.1:50051 (TLS and\n"
                                     "a token from $SEMAP_TLS_CA and $SEMAP_TOKEN, docs/security.md)", ""})
        .Add({"json", "", "print results as JSON instead of text", ""})
        .Add({"help", "", "show this text", ""})
        .Section("command options")
        .Add({"name", "TEXT", "map create: the site's display name", ""})
        .Add({"resolution", "METRES", "map create: the cell size", "0.05"})
        .Add({"objects", "", "map export: draw the learned objects (PNG)", ""})
        .Add({"labelled", "", "objects: only named ones", ""})
        .Add({"unlabelled", "", "objects: only unnamed ones", ""})
        .Add({"moving", "", "objects: things that move on their own (people, pets,\nrobots) too", ""})
        .Add({"near", "X Y R", "objects: within R metres of X, Y, nearest first", "", 3})
        .Add({"since", "UNIXTIME", "objects, people: seen since then", ""})
        .Add({"remove", "", "label: remove the name", ""})
        .Add({"from", "X Y", "looks: where the robot stands (map frame, metres)", "0 0", 2})
        .Add({"max", "N", "looks, questions: at most N (the server takes 1 to 20)", "5, 3"})
        .Add({"pictures", "DIR", "questions: write each question's picture (PNG) into DIR", ""})
        .Footer("exit status: 0 on success, 1 when the server answers with an error, 2 on bad usage.\n");
    return f;
  }();
  return *kFlags;
}

struct Cli {
  std::string server;
  bool json = false;
  semap::client::ObjectCommand objects;  // the object commands' options
  bool draw_objects = false;              // map export --objects
  std::vector<std::string> words;  // command and its arguments, options removed
  std::string name;
  double resolution = 0.0;
};

int Usage(const std::string& problem) {
  std::cerr << "semap: " << problem << "\n\n" << CliFlags().Help();
  return 2;
}

std::string Extent(const semap::v1::MapInfo& map) {
  if (map.width() == 0) return "nothing mapped yet";
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << map.width() * map.resolution() << " x "
      << map.height() * map.resolution() << " m (" << map.width() << " x " << map.height()
      << " cells, origin " << map.origin().x() << ", " << map.origin().y() << ")";
  return out.str();
}

void PrintMap(const semap::v1::MapInfo& map, bool with_sessions) {
  std::cout << map.site_id();
  if (!map.display_name().empty()) std::cout << " \"" << map.display_name() << "\"";
  if (!map.unavailable().empty()) {
    std::cout << ": " << map.resolution() << " m cells, not described now (" << map.unavailable() << ")\n";
    return;
  }
  std::cout << ": " << map.resolution() << " m cells, " << Extent(map) << ", " << map.known_cells()
            << " cells observed, " << map.sessions_size() << " session(s)\n";
  if (!with_sessions) return;
  for (const auto& s : map.sessions()) {
    std::cout << "  session " << s.session_id() << " robot " << (s.robot_id().empty() ? "-" : s.robot_id())
              << ": " << s.frames_accepted() << " frames accepted, " << s.frames_rejected()
              << " rejected, last sequence " << s.last_sequence() << "\n";
  }
}

bool WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int Export(semap::client::SemapClient& client, const Cli& cli, const std::string& site,
           const std::string& file) {
  const bool pgm = EndsWith(file, ".pgm"), png = EndsWith(file, ".png");
  if (!pgm && !png) return Usage("map export: FILE must end in .pgm or .png");
  const std::string base = file.substr(file.find_last_of('/') + 1);
  if (cli.draw_objects && !png) return Usage("map export: --objects needs a .png FILE");
  auto map = client.GetStaticMap(site, pgm ? semap::v1::MAP_FORMAT_PGM_YAML : semap::v1::MAP_FORMAT_PNG, base,
                                 cli.draw_objects);
  if (!map.ok()) return Fail(map.status());
  if (!WriteFile(file, map->data())) return Fail(absl::PermissionDeniedError(absl::StrCat("cannot write ", file)));
  std::string yaml_path;
  if (pgm) {
    yaml_path = file.substr(0, file.size() - 4) + ".yaml";
    if (!WriteFile(yaml_path, map->yaml())) {
      return Fail(absl::PermissionDeniedError(absl::StrCat("cannot write ", yaml_path)));
    }
  }
  if (cli.json) {
    semap::v1::StaticMap meta = *map;
    meta.clear_data();
    PrintJson(meta);
  } else {
    std::cout << "wrote " << file << (yaml_path.empty() ? "" : " and " + yaml_path) << ": "
              << map->width() << " x " << map->height() << " cells at " << map->resolution() << " m\n";
  }
  return 0;
}

int Health(semap::client::SemapClient& client, const Cli& cli) {
  auto health = client.Health();
  if (!health.ok()) return Fail(health.status());
  if (cli.json) {
    std::cout << "{\"server\": \"" << client.address() << "\", \"status\": \"" << *health << "\"}\n";
  } else {
    std::cout << client.address() << ": " << *health << "\n";
  }
  return *health == "SERVING" ? 0 : 1;
}

int Maps(semap::client::SemapClient& client, const Cli& cli) {
  auto maps = client.ListMaps();
  if (!maps.ok()) return Fail(maps.status());
  if (cli.json) {
    PrintJson(*maps);
  } else if (maps->maps().empty()) {
    std::cout << "no maps yet; create one with: semap map create SITE\n";
  } else {
    for (const auto& map : maps->maps()) PrintMap(map, false);
  }
  if (!cli.json && maps->storage_failures() > 0) {
    std::cout << "storage: " << maps->storage_failures() << " writes failed since the server started, "
              << maps->storage_failures_in_a_row() << " of the latest in a row; last: " << maps->last_storage_error()
              << "\n";
  }
  return 0;
}

// `map VERB SITE [FILE]`; nullopt when the words are not a map command.
std::optional<int> MapCommand(semap::client::SemapClient& client, const Cli& cli) {
  const std::vector<std::string>& w = cli.words;
  const std::string& verb = w[1];
  const std::string& site = w[2];
  if (verb == "create" && w.size() == 3) {
    auto map = client.CreateMap(site, cli.name, cli.resolution);
    if (!map.ok()) return Fail(map.status());
    cli.json ? PrintJson(*map) : PrintMap(*map, true);
    return 0;
  }
  if (verb == "show" && w.size() == 3) {
    auto map = client.GetMap(site);
    if (!map.ok()) return Fail(map.status());
    cli.json ? PrintJson(*map) : PrintMap(*map, true);
    return 0;
  }
  if (verb == "delete" && w.size() == 3) {
    if (absl::Status deleted = client.DeleteMap(site); !deleted.ok()) return Fail(deleted);
    if (cli.json) {
      std::cout << "{\"deleted\": \"" << site << "\"}\n";
    } else {
      std::cout << "deleted " << site << "\n";
    }
    return 0;
  }
  if (verb == "export" && w.size() == 4) return Export(client, cli, site, w[3]);
  return std::nullopt;
}

int Run(const Cli& cli) {
  const std::vector<std::string>& w = cli.words;
  semap::client::SemapClient client(semap::client::ResolveServerAddress(cli.server));
  if (semap::client::IsObjectCommand(w[0])) {
    semap::client::ObjectsClient objects(client.channel(), client.address());
    semap::client::ObjectCommand command = cli.objects;
    command.words = w;
    command.json = cli.json;
    return semap::client::RunObjectCommand(objects, command);
  }
  if (w[0] == "health" && w.size() == 1) return Health(client, cli);
  if (w[0] == "maps" && w.size() == 1) return Maps(client, cli);
  if (w[0] == "map" && w.size() >= 3) {
    if (std::optional<int> done = MapCommand(client, cli)) return *done;
  }
  return Usage("unknown command or wrong arguments: " + absl::StrJoin(w, " "));
}

}  // namespace

// The command line as the CLI's options; 0 if they hold, else Usage's exit code.
int ToCli(const semap::flags::ParsedFlags& flags, Cli& cli) {
  cli.server = flags.Get("server", "");
  cli.json = flags.Has("json");
  cli.draw_objects = flags.Has("objects");
  cli.objects.labelled = flags.Has("labelled");
  cli.objects.unlabelled = flags.Has("unlabelled");
  cli.objects.moving = flags.Has("moving");
  cli.objects.remove = flags.Has("remove");
  cli.name = flags.Get("name", "");
  cli.words = flags.positional;
  if (flags.values.contains("near")) {
    std::vector<double> near(3);
    std::istringstream in(flags.values.at("near"));
    if (!(in >> near[0] >> near[1] >> near[2]) || !(near[2] > 0)) {
      return Usage("--near takes X Y RADIUS (metres, radius > 0)");
    }
    cli.objects.near = near;
  }
  if (flags.values.contains("from")) {
    std::vector<double> from(2);
    std::istringstream in(flags.values.at("from"));
    if (!(in >> from[0] >> from[1]) || !std::isfinite(from[0]) || !std::isfinite(from[1])) {
      return Usage("--from takes X Y (metres)");
    }
    cli.objects.from = from;
  }
  if (flags.values.contains("max") &&
      (!absl::SimpleAtoi(flags.values.at("max"), &cli.objects.max_results) || cli.objects.max_results < 1)) {
    return Usage("--max takes a whole number of at least 1");
  }
  if (flags.values.contains("pictures")) cli.objects.pictures = flags.values.at("pictures");
  if (flags.values.contains("since") &&
      (!absl::SimpleAtod(flags.values.at("since"), &cli.objects.since) || cli.objects.since < 0)) {
    return Usage("--since takes a Unix time");
  }
  if (flags.values.contains("resolution") && !absl::SimpleAtod(flags.values.at("resolution"), &cli.resolution)) {
    return Usage("--resolution must be a number of metres");
  }
  return 0;
}

int main(int argc, char** argv) {
  absl::StatusOr<semap::flags::ParsedFlags> flags = CliFlags().Parse(std::vector<std::string>(argv + 1, argv + argc));
  if (!flags.ok()) return Usage(std::string(flags.status().message()));
  if (flags->help) {
    std::cout << CliFlags().Help();
    return 0;
  }
  Cli cli;
  if (int bad = ToCli(*flags, cli); bad != 0) return bad;
  if (cli.words.empty()) return Usage("no command given");
  return Run(cli);
}
