// semap-agent: streams a robot's frames to semap-server, from the simulator or a real log.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/objects_client.h"
#include "flags/flag_set.h"
#include "client/semap_client.h"
#include "robot-agent/frame_to_proto.h"
#include "robot-agent/look_again.h"
#include "robot-agent/replay/carmen_log.h"
#include "robot-agent/replay/pcd_frames.h"
#include "robot-agent/resuming_streamer.h"
#include "robot-agent/sim/render.h"
#include "robot-agent/sim/room_scenario.h"
#include "robot-agent/sim/scenario.h"

namespace {

// Every flag of semap-agent; --help is made from these.
const semap::flags::FlagSet& AgentFlags() {
  static const semap::flags::FlagSet* const kFlags = [] {
    auto* f = new semap::flags::FlagSet(
        "usage: semap-agent SOURCE [options]\n\n"
        "sources:\n"
        "  sim      the seeded house/lab simulator (laser, optional RGB-D, odometry drift)\n"
        "  replay FILE\n"
        "           a real CARMEN log (FLASER, ROBOTLASER1, RAWLASER1, ODOM; plain or .gz),\n"
        "           with the poses the file carries\n"
        "  room     a robot looping in an empty rectangular room (the smallest known map)\n"
        "  pcd DIR  a directory of organised PCD frames (a Kinect's, PCL's recorders), sent in\n"
        "           name order as RGB-D frames from a robot standing still, each with a laser\n"
        "           scan made from its points 0.05 to 1 m above the floor (--camera-only: none)\n");
    f->Section("common options")
        .Add({"server", "HOST:PORT", "the server; default $SEMAP_SERVER, else 127.0.0.1:50051 (TLS and\n"
                                     "a token from $SEMAP_TLS_CA and $SEMAP_TOKEN, docs/security.md)", ""})
        .Add({"site", "ID", "the site to feed, created if missing", "sim: sim, replay: log, pcd: pcd, room: room"})
        .Add({"rate", "realtime|max|HZ", "send at the recording's pace, as fast as the server takes\n"
                                         "frames, or at HZ frames per second", "realtime"})
        .Add({"frames", "N", "stop after N frames in all (0 = everything; room: its frame count)", "0"})
        .Add({"help", "", "show this text", ""})
        .Section("sim options")
        .Add({"world", "NAME|FILE", "house, lab, hall, corridor or office, or a world file (JSON)",
              "house; lab for approach/spiral"})
        .Add({"scenario", "KIND", "exploration, days, approach or spiral", "exploration"})
        .Add({"runs", "N", "runs (days), trajectories per object (approach, spiral); 0 = default", ""})
        .Add({"seed", "N", "the same seed gives the same frames, bit for bit (room too)", "1"})
        .Add({"objects", "A,B,...", "approach/spiral: the object types recorded", "all movable types"})
        .Add({"moved", "N", "days: objects moved between runs", "8"})
        .Add({"added", "N", "days: objects brought between runs", "1"})
        .Add({"removed", "N", "days: objects taken away between runs", "1"})
        .Add({"no-person", "", "no walking person", ""})
        .Add({"laser-rate", "HZ", "laser scans per second", "40"})
        .Add({"rgbd-rate", "HZ", "RGB-D frames per second (0 = none)", "0"})
        .Add({"rgbd-size", "WxH", "RGB-D image size", "640x480"})
        .Add({"small-things", "N", "exploration, days: small things (mugs, a bottle, a book) on the\n"
                                   "world's tables, desks and counters; days move two a run", "0"})
        .Add({"laser", "NAME", "hokuyo (270 degrees, 1081 beams, 30 m) or sick (180 degrees,\n"
                               "361 beams, 80 m)", "hokuyo"})
        .Add({"odometry", "MODEL", "odometry error: default (2 % noise), exact, scale1 (1 %),\n"
                                   "scale3 (3 % too long), bias (2 degrees of heading per metre)", "default"})
        .Add({"no-drift", "", "exact odometry (the same as --odometry exact)", ""})
        .Add({"look-again", "BUDGET", "exploration, days: after each tour, drive the routes the server\n"
                                      "suggests (SuggestLooks) for up to BUDGET times the tour's length\n"
                                      "(0.5: half as many metres again), streaming as it goes; not after\n"
                                      "the tour that makes the map", "0: none"})
        .Add({"own-poses", "", "the robot localises itself: each frame carries its pose in the map\n"
                               "frame (the true pose with 2 cm and 0.6 degrees of error), which\n"
                               "the server checks against the map instead of localising it", ""})
        .Add({"camera-only-from", "RUN", "days: from this run on (0: the first) the robot has no laser,\n"
                                         "only its camera; needs --own-poses and --rgbd-rate. On a\n"
                                         "site no laser mapped, what it segments off the floor and\n"
                                         "walls counts as things", "never"})
        .Add({"render", "FILE.png", "draw the world, objects, trajectories and one scan", ""})
        .Add({"render-only", "", "draw and exit without streaming", ""})
        .Section("replay, pcd and room options")
        .Add({"session", "ID", "the session id", "replay: the file's name; pcd: the directory's; room: room-<seed>"})
        .Add({"every", "N", "replay: send every N-th scan", "1"})
        .Add({"width", "M", "room: its width in metres", "6"})
        .Add({"height", "M", "room: its depth in metres", "4"})
        .Section("sim and pcd options")
        .Add({"camera-height", "M", "the camera's height above the floor (with --camera-tilt)",
              "sim: 0.9; pcd: found from the floor in the first frame"})
        .Add({"camera-tilt", "DEG", "how far the camera looks down from level", "sim: 20; pcd: as --camera-height"})
        .Section("pcd options")
        .Add({"interval", "S", "seconds between frames whose names hold no time (PCL's\n"
                               "frame_YYYYMMDDTHHMMSS.ffffff.pcd do)", "0.5"})
        .Add({"repeat", "N", "send the frames N times over, as a robot standing still watching\n"
                             "(one cloud makes a camera track of N views; 5 are learned)", "1"})
        .Add({"camera-only", "", "frames carry no made-up laser scan: a robot with only a depth\n"
                                 "camera; on a site no laser mapped, what the camera segments\n"
                                 "off the floor and walls is learned as things", ""});
    return f;
  }();
  return *kFlags;
}

int Usage(const std::string& problem) {
  std::cerr << "semap-agent: " << problem << "\n\nsee semap-agent --help\n";
  return 2;
}

// A session to stream: its id and where its frames come from.
struct SessionSource {
  std::string session_id;
  std::function<std::optional<semap::SensorFrame>()> next;
  std::size_t expected = 0;  // frames, for the progress line
  // Once it has been streamed: a session to stream after it, asked of the server (the
  // simulated robot looking again after its tour), if any; told whether the session
  // made the map (the server placed its frames by their odometry).
  std::function<absl::StatusOr<std::optional<SessionSource>>(semap::client::SemapClient&, bool made_map)> then;
};

struct Totals {
  uint64_t sent = 0, accepted = 0, rejected = 0, events = 0, sessions = 0;
  int reconnects = 0;
  uint64_t replayed = 0;  // frames the server had stored, sent again to rebuild tracks
  // Tracks the server ended, and those that came with a graph-of-views model.
  uint64_t tracks_ended = 0, models = 0, model_nodes = 0, model_edges = 0;
  // Learning steps the server reported, and the learned objects they named.
  uint64_t learned = 0, discarded = 0;
  std::set<uint64_t> objects;
};

class Progress {
 public:
  Progress(std::size_t total) : total_(total), tty_(isatty(STDERR_FILENO) != 0) {}
  void Update(const std::string& session, uint64_t accepted, uint64_t rejected, bool force = false) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(tty_ ? 200 : 2000)) return;
    last_ = now;
    std::cerr << (tty_ ? "\r" : "") << "semap-agent: " << session << ": " << accepted << " accepted, " << rejected
              << " rejected" << (total_ ? absl::StrCat(" of ", total_, " frames in all") : "") << (tty_ ? "   " : "\n")
              << std::flush;
  }
  void Done() {
    if (tty_) std::cerr << "\n";
  }

 private:
  std::size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point last_{};
};

struct Common {
  std::string server, site, rate = "realtime";
  uint64_t max_frames = 0;
};

// The site exists, or is created. A server with tokens lets only an admin create sites
// (docs/security.md); an agent's token reads and streams.
absl::Status EnsureSite(semap::client::SemapClient& client, const std::string& site) {
  const absl::StatusOr<semap::v1::MapInfo> info = client.GetMap(site);
  if (info.ok()) return absl::OkStatus();
  if (!absl::IsNotFound(info.status())) return info.status();
  const absl::StatusOr<semap::v1::MapInfo> created = client.CreateMap(site, "", 0.0);
  if (created.ok() || absl::IsAlreadyExists(created.status())) return absl::OkStatus();
  if (absl::IsPermissionDenied(created.status())) {
    return absl::PermissionDeniedError(absl::StrCat("site ", site, " does not exist, and this token may not create it: ",
                                                    "an admin creates it (semap map create ", site, ")"));
  }
  return created.status();
}

// How fast frames go: as recorded (realtime), at a fixed rate (hz > 0), or as fast as the
// server takes them (max).
struct Pace {
  bool realtime = true;
  double hz = 0.0;
};

// A session's frames as the server's messages, paced, each counted against the budget
// that --max-frames leaves.
std::function<std::optional<semap::v1::SensorFrame>()> PacedFrames(const Common& common, SessionSource& session,
                                                                   Pace pace, uint64_t& budget) {
  const auto start = std::chrono::steady_clock::now();
  auto first_stamp = std::make_shared<double>(NAN);
  auto index = std::make_shared<uint64_t>(0);
  return [&common, &session, &budget, pace, start, first_stamp, index]() -> std::optional<semap::v1::SensorFrame> {
    if (budget == 0) return std::nullopt;
    std::optional<semap::SensorFrame> frame = session.next();
    if (!frame) return std::nullopt;
    --budget;
    if (std::isnan(*first_stamp)) *first_stamp = frame->timestamp;
    if (pace.realtime) {
      std::this_thread::sleep_until(start + std::chrono::duration<double>(frame->timestamp - *first_stamp));
    } else if (pace.hz > 0) {
      std::this_thread::sleep_until(start + std::chrono::duration<double>(*index / pace.hz));
    }
    ++*index;
    frame->site_id = common.site;
    frame->session_id = session.session_id;
    return semap::agent::ToProto(*frame);
  };
}

// What one event adds to the totals: learning steps, the objects they named, ended tracks.
void CountEvent(const semap::v1::PerceptionEvent& event, Totals& totals) {
  if (event.has_recognition() && !event.recognition().provisional()) {
    ++totals.learned;
    if (event.recognition().kept()) {
      totals.objects.insert(event.recognition().object_id());
    } else {
      ++totals.discarded;
    }
  }
  if (event.has_track_ended()) {
    ++totals.tracks_ended;
    if (event.track_ended().model_nodes() > 0) {
      ++totals.models;
      totals.model_nodes += event.track_ended().model_nodes();
      totals.model_edges += event.track_ended().model_edges();
    }
  }
}

// Streams one session to its end, with progress and each rejected frame on stderr.
absl::Status StreamOne(semap::client::SemapClient& client, const Common& common, SessionSource& session, Pace pace,
                       uint64_t& budget, Totals& totals, Progress& progress, bool& made_map) {
  uint64_t accepted = 0, rejected = 0;
  made_map = false;
  auto on_event = [&](const semap::v1::PerceptionEvent& event) {
    if (event.has_frame_accepted()) {
      ++accepted;
      made_map |= event.frame_accepted().source() == semap::v1::LOCALISATION_SOURCE_ODOMETRY_AS_MAP_FRAME;
    }
    CountEvent(event, totals);
    if (event.has_frame_rejected()) {
      ++rejected;
      std::cerr << "\nsemap-agent: " << session.session_id << " frame " << event.frame_rejected().sequence()
                << " rejected: " << event.frame_rejected().reason() << "\n";
    }
    progress.Update(session.session_id, accepted, rejected);
  };
  const semap::agent::SessionStreamSummary s = semap::agent::StreamSession(
      client, common.site, session.session_id, PacedFrames(common, session, pace, budget), on_event);
  progress.Update(session.session_id, accepted, rejected, true);
  totals.sent += s.frames_sent;
  totals.accepted += s.frames_accepted;
  totals.rejected += s.frames_rejected;
  totals.events += s.events_received;
  totals.reconnects += s.reconnects;
  totals.replayed += s.frames_replayed;
  ++totals.sessions;
  return s.status;
}

void PrintTotals(const Common& common, const Totals& totals) {
  std::cout << "semap-agent: site " << common.site << ": " << totals.sessions << " session(s), " << totals.sent
            << " frames sent, " << totals.accepted << " accepted, " << totals.rejected << " rejected, "
            << totals.events << " events received";
  if (totals.reconnects) {
    std::cout << ", " << totals.reconnects << " reconnect(s), " << totals.replayed
              << " stored frames replayed to rebuild the tracks a restart cut";
  }
  std::cout << std::endl;
  if (totals.tracks_ended > 0) {
    std::cout << "semap-agent: " << totals.tracks_ended << " tracks ended, " << totals.models
              << " with a graph-of-views model";
    if (totals.models > 0) {
      std::cout << " (on average " << totals.model_nodes / totals.models << " laser words and "
                << totals.model_edges / totals.models << " edges)";
    }
    std::cout << std::endl;
  }
  if (totals.learned > 0) {
    std::cout << "semap-agent: " << totals.learned << " observations learned (" << totals.discarded
              << " added nothing new), recognised as " << totals.objects.size() << " objects" << std::endl;
  }
}

// What the memory holds now, after merges and forgetting, is the server's to say.
void PrintObjectsKnown(semap::client::SemapClient& client, const std::string& site) {
  semap::client::ObjectsClient objects(client.channel(), client.address());
  semap::v1::ListObjectsRequest everything;
  everything.set_site_id(site);
  everything.set_include_moving(true);
  if (absl::StatusOr<std::vector<semap::v1::ObjectSummary>> listed = objects.ListObjects(everything); listed.ok()) {
    const auto named = std::count_if(listed->begin(), listed->end(), [](const auto& o) { return !o.label().empty(); });
    const auto moving =
        std::count_if(listed->begin(), listed->end(), [](const auto& o) { return o.moves_on_its_own(); });
    std::cout << "semap-agent: site " << site << " now knows " << listed->size() << " objects (" << named
              << " named, " << moving << " that move on their own)" << std::endl;
  }
}

int Stream(const Common& common, std::vector<SessionSource> sessions, std::size_t total_frames) {
  semap::client::SemapClient client(semap::client::ResolveServerAddress(common.server));
  if (absl::Status site = EnsureSite(client, common.site); !site.ok()) {
    std::cerr << "semap-agent: cannot use site " << common.site << ": " << site << "\n";
    return 1;
  }
  Pace pace;
  pace.realtime = common.rate == "realtime";
  if (!pace.realtime && common.rate != "max") pace.hz = std::stod(common.rate);
  Totals totals;
  Progress progress(total_frames);
  uint64_t budget = common.max_frames ? common.max_frames : UINT64_MAX;
  for (SessionSource& first : sessions) {
    std::optional<SessionSource> session = first;
    while (session && budget > 0) {
      bool made_map = false;
      if (absl::Status streamed = StreamOne(client, common, *session, pace, budget, totals, progress, made_map);
          !streamed.ok()) {
        progress.Done();
        std::cerr << "semap-agent: session " << session->session_id << " failed: " << streamed << "\n";
        return 1;
      }
      if (!session->then || budget == 0) break;  // a tour cut short by --frames is not looked after
      absl::StatusOr<std::optional<SessionSource>> next = session->then(client, made_map);
      if (!next.ok()) {
        progress.Done();
        std::cerr << "semap-agent: after session " << session->session_id << ": " << next.status() << "\n";
        return 1;
      }
      session = std::move(*next);
    }
  }
  progress.Done();
  PrintTotals(common, totals);
  PrintObjectsKnown(client, common.site);
  return totals.rejected == 0 ? 0 : 1;
}

// What the command line said.
using Args = semap::flags::ParsedFlags;

bool ParseNumber(const std::string& text, double min, double max, double& out) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(v >= min && v <= max)) return false;
  out = v;
  return true;
}

// --camera-height and --camera-tilt, both or neither: metres and degrees.
struct CameraHeightAndTilt {
  double height_m = 0.0, tilt_deg = 0.0;
};
absl::StatusOr<std::optional<CameraHeightAndTilt>> CameraFlags(const Args& args) {
  const bool height = args.values.contains("camera-height"), tilt = args.values.contains("camera-tilt");
  if (!height && !tilt) return std::nullopt;
  CameraHeightAndTilt c;
  if (!height || !tilt) return absl::InvalidArgumentError("give --camera-height and --camera-tilt together");
  if (!ParseNumber(args.values.at("camera-height"), 0.05, 5, c.height_m)) {
    return absl::InvalidArgumentError("--camera-height must be 0.05 to 5 metres");
  }
  if (!ParseNumber(args.values.at("camera-tilt"), -30, 89, c.tilt_deg)) {
    return absl::InvalidArgumentError("--camera-tilt must be -30 to 89 degrees");
  }
  return c;
}

// The scenario the sim flags describe; INVALID_ARGUMENT names a flag out of range.
// --camera-height, --camera-tilt and --rgbd-size.
absl::Status SetSimCamera(const Args& args, semap::sim::ScenarioOptions& options) {
  absl::StatusOr<std::optional<CameraHeightAndTilt>> camera = CameraFlags(args);
  if (!camera.ok()) return camera.status();
  if (*camera) {
    options.camera.mount_z_m = (*camera)->height_m;
    options.camera.tilt_down_deg = (*camera)->tilt_deg;
  }
  if (!args.values.contains("rgbd-size")) return absl::OkStatus();
  std::vector<std::string> wh = absl::StrSplit(args.values.at("rgbd-size"), 'x');
  double w = 0, h = 0;
  if (wh.size() != 2 || !ParseNumber(wh[0], 8, 4096, w) || !ParseNumber(wh[1], 8, 4096, h)) {
    return absl::InvalidArgumentError("--rgbd-size must be WIDTHxHEIGHT, e.g. 160x120");
  }
  options.camera.width = static_cast<uint32_t>(w);
  options.camera.height = static_cast<uint32_t>(h);
  return absl::OkStatus();
}

// --own-poses and --camera-only-from.
absl::Status SetOwnLocaliserAndLaser(const Args& args, semap::sim::ScenarioOptions& options) {
  if (args.Has("own-poses")) options.own_localiser = semap::sim::ScenarioOptions::OwnLocaliser{};
  if (!args.values.contains("camera-only-from")) return absl::OkStatus();
  double run = 0;
  if (!ParseNumber(args.values.at("camera-only-from"), 0, 10000, run)) {
    return absl::InvalidArgumentError("--camera-only-from must be a run number, 0 or more");
  }
  if (!options.own_localiser || options.rgbd_rate_hz <= 0) {
    return absl::InvalidArgumentError(
        "--camera-only-from needs --own-poses and --rgbd-rate: without a laser the robot is placed by its own "
        "poses and sees by its camera");
  }
  options.camera_only_from_run = static_cast<int>(run);
  return absl::OkStatus();
}

absl::StatusOr<semap::sim::ScenarioOptions> SimOptions(const Args& args) {
  semap::sim::ScenarioOptions options;
  absl::StatusOr<semap::sim::ScenarioKind> kind = semap::sim::ParseScenarioKind(args.Get("scenario", "exploration"));
  if (!kind.ok()) return absl::InvalidArgumentError(kind.status().message());
  options.kind = *kind;
  const bool single_object = *kind == semap::sim::ScenarioKind::kApproach || *kind == semap::sim::ScenarioKind::kSpiral;
  options.world = args.Get("world", single_object ? "lab" : "house");
  double v = 0;
  auto number = [&](const char* flag, double min, double max, double fallback) -> std::optional<double> {
    if (!args.values.contains(flag)) return fallback;
    if (!ParseNumber(args.values.at(flag), min, max, v)) return std::nullopt;
    return v;
  };
  const auto runs = number("runs", 0, 10000, 0), seed = number("seed", 0, 1e18, 1),
             moved = number("moved", 0, 1000, 8), added = number("added", 0, 1000, 1),
             removed = number("removed", 0, 1000, 1), laser = number("laser-rate", 0.1, 1000, 40),
             rgbd = number("rgbd-rate", 0, 60, 0), small = number("small-things", 0, 100, 0);
  if (!runs || !seed || !moved || !added || !removed || !laser || !rgbd || !small) {
    return absl::InvalidArgumentError("a numeric sim option is out of range (see --help)");
  }
  options.runs = static_cast<int>(*runs);
  options.seed = static_cast<uint64_t>(*seed);
  options.moved_per_run = static_cast<int>(*moved);
  options.added_per_run = static_cast<int>(*added);
  options.removed_per_run = static_cast<int>(*removed);
  options.laser_rate_hz = *laser;
  options.rgbd_rate_hz = *rgbd;
  options.small_things = static_cast<int>(*small);
  options.person = !args.Has("no-person");
  absl::StatusOr<semap::sim::LaserModel> laser_model = semap::sim::LaserByName(args.Get("laser", "hokuyo"));
  if (!laser_model.ok()) return absl::InvalidArgumentError(laser_model.status().message());
  options.laser = *laser_model;
  absl::StatusOr<semap::sim::OdometryModel> odometry =
      semap::sim::OdometryByName(args.Has("no-drift") ? "exact" : args.Get("odometry", "default"));
  if (!odometry.ok()) return absl::InvalidArgumentError(odometry.status().message());
  options.odometry = *odometry;
  if (args.values.contains("objects")) {
    options.object_types = absl::StrSplit(args.values.at("objects"), ',', absl::SkipEmpty());
  }
  if (absl::Status camera = SetSimCamera(args, options); !camera.ok()) return camera;
  if (absl::Status own = SetOwnLocaliserAndLaser(args, options); !own.ok()) return own;
  return options;
}

// Draws the scenario a third into its first run (--render), from a throwaway runner so
// that the streamed frames start at the beginning.
absl::Status RenderPreview(const semap::sim::ScenarioOptions& options, const semap::sim::ScenarioRunner& runner,
                           const std::string& path) {
  absl::StatusOr<std::unique_ptr<semap::sim::ScenarioRunner>> preview = semap::sim::ScenarioRunner::Create(options);
  if (!preview.ok()) return preview.status();
  std::optional<semap::sim::SimFrame> sample;
  const std::size_t wanted = std::min<std::size_t>(runner.runs().front().trajectory.size() / 3, 2000);
  for (std::size_t i = 0; i <= wanted; ++i) sample = (*preview)->Next();
  return semap::sim::RenderScenario(**preview, *sample, path);
}

// After run r's tour: the looks the server suggests within the budget, going on with the
// run's session, with what they cost on stderr; nothing when none fits.
absl::StatusOr<std::optional<SessionSource>> LookAgain(semap::client::SemapClient& client,
                                                       const std::shared_ptr<semap::sim::ScenarioRunner>& runner,
                                                       std::size_t r, double budget) {
  semap::client::ObjectsClient objects(client.channel(), client.address());
  absl::StatusOr<semap::agent::SimulatedLooks> looks = semap::agent::StartSimulatedLooks(objects, *runner, r, budget);
  if (!looks.ok()) return looks.status();
  if (looks->frames == 0) {
    std::cerr << "\nsemap-agent: run " << r + 1 << ": no look the server suggests fits within " << looks->budget_m
              << " m\n";
    return std::nullopt;
  }
  std::cerr << "\nsemap-agent: run " << r + 1 << ": looking again at " << looks->plan.objects.size() << " object(s): "
            << std::fixed << std::setprecision(1) << looks->plan.metres << " m of " << looks->budget_m << ", "
            << looks->frames / runner->options().laser_rate_hz / 60.0 << " min\n"
            << std::defaultfloat;
  return SessionSource{runner->runs()[r].session_id,  // the tour's session goes on
                       [runner]() -> std::optional<semap::SensorFrame> {
                         std::optional<semap::sim::SimFrame> sim = runner->NextLook();
                         if (!sim) return std::nullopt;
                         return std::move(sim->frame);
                       },
                       looks->frames, nullptr};
}

// One session per run; frames come from the shared runner in order. With a look-again
// budget, each run's tour is followed by the looks the server suggests.
std::vector<SessionSource> SimSessions(const std::shared_ptr<semap::sim::ScenarioRunner>& runner, double look_budget) {
  std::vector<SessionSource> sessions;
  auto pending = std::make_shared<std::optional<semap::sim::SimFrame>>();
  for (std::size_t r = 0; r < runner->runs().size(); ++r) {
    const std::string session = runner->runs()[r].session_id;
    sessions.push_back({session,
                        [runner, pending, r]() -> std::optional<semap::SensorFrame> {
                          if (!pending->has_value()) *pending = runner->Next();
                          if (!pending->has_value() || (*pending)->truth.run != static_cast<int>(r)) return std::nullopt;
                          semap::SensorFrame frame = std::move((*pending)->frame);
                          pending->reset();
                          return frame;
                        },
                        runner->runs()[r].trajectory.size(), nullptr});
    if (look_budget > 0) {
      sessions.back().then = [runner, r, look_budget](semap::client::SemapClient& client,
                                                      bool made_map) -> absl::StatusOr<std::optional<SessionSource>> {
        // The session that made the map learned nothing (what stands in it is structure),
        // and a look going on with it would grow the map from odometry alone.
        if (made_map) return std::nullopt;
        return LookAgain(client, runner, r, look_budget);
      };
    }
  }
  return sessions;
}

int RunSim(const Args& args, Common common) {
  absl::StatusOr<semap::sim::ScenarioOptions> options = SimOptions(args);
  if (!options.ok()) return Usage(std::string(options.status().message()));
  if (common.site.empty()) common.site = "sim";
  options->site_id = common.site;
  absl::StatusOr<std::unique_ptr<semap::sim::ScenarioRunner>> created = semap::sim::ScenarioRunner::Create(*options);
  if (!created.ok()) {
    std::cerr << "semap-agent: " << created.status().message() << "\n";
    return 2;
  }
  std::shared_ptr<semap::sim::ScenarioRunner> runner = std::move(*created);
  std::cerr << "semap-agent: " << semap::sim::ScenarioKindName(options->kind) << " in " << runner->world().name
            << ", seed " << options->seed << ": " << runner->runs().size() << " run(s), " << runner->total_frames()
            << " frames\n";
  if (args.values.contains("render")) {
    if (absl::Status drawn = RenderPreview(*options, *runner, args.values.at("render")); !drawn.ok()) {
      std::cerr << "semap-agent: " << drawn.message() << "\n";
      return 1;
    }
    std::cerr << "semap-agent: drew " << args.values.at("render") << "\n";
    if (args.Has("render-only")) return 0;
  }
  double look_budget = 0;
  if (args.values.contains("look-again")) {
    if (!ParseNumber(args.values.at("look-again"), 0, 100, look_budget)) {
      return Usage("--look-again takes a share of the tour's length, 0 to 100 (0.5: half as many metres again)");
    }
    if (look_budget > 0 && options->kind != semap::sim::ScenarioKind::kExploration &&
        options->kind != semap::sim::ScenarioKind::kDays) {
      return Usage("--look-again goes with the exploration and days scenarios (they have tours)");
    }
  }
  return Stream(common, SimSessions(runner, look_budget), runner->total_frames());
}

// --session, else the file's or directory's name, with what a session id may not hold
// made '_'.
std::string SessionId(const Args& args, std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  std::string session = args.Get("session", path.substr(path.find_last_of('/') + 1));
  for (char& c : session) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  return session;
}

int RunReplay(const Args& args, Common common) {
  if (args.positional.size() != 2) return Usage("replay needs exactly one FILE");
  const std::string path = args.positional[1];
  double every = 1;
  if (args.values.contains("every") && !ParseNumber(args.values.at("every"), 1, 1e6, every)) {
    return Usage("--every must be a whole number >= 1");
  }
  absl::StatusOr<semap::replay::CarmenLog> log = semap::replay::ReadCarmenLog(path);
  if (!log.ok()) {
    std::cerr << "semap-agent: " << log.status().message() << "\n";
    return 2;
  }
  const std::string session = SessionId(args, path);
  if (common.site.empty()) common.site = "log";
  std::cerr << "semap-agent: " << path << ": " << log->scans.size() << " scans (" << log->flaser << " FLASER, "
            << log->robotlaser << " ROBOTLASER1, " << log->rawlaser << " RAWLASER1), " << log->odom << " ODOM\n";
  auto scans = std::make_shared<std::vector<semap::replay::LogScan>>(std::move(log->scans));
  auto index = std::make_shared<std::size_t>(0);
  auto sequence = std::make_shared<uint64_t>(0);
  auto last_stamp = std::make_shared<double>(-INFINITY);
  const auto step = static_cast<std::size_t>(every);
  SessionSource source{session,
                       [scans, index, sequence, last_stamp, step]() -> std::optional<semap::SensorFrame> {
                         if (*index >= scans->size()) return std::nullopt;
                         const semap::replay::LogScan& s = (*scans)[*index];
                         *index += step;
                         semap::SensorFrame frame;
                         frame.robot_id = "log";
                         frame.sequence = ++*sequence;
                         // Some logs have broken stamps (0, wrapped, or rounded): keep
                         // time from going backwards, as the contract requires.
                         *last_stamp = std::isfinite(s.timestamp) ? std::max(*last_stamp, s.timestamp)
                                                                   : std::max(*last_stamp, 0.0);
                         frame.timestamp = *last_stamp;
                         frame.odometry = s.robot_pose;
                         frame.scan = s.scan;
                         return frame;
                       },
                       scans->size() / step, nullptr};
  return Stream(common, {source}, scans->size() / step);
}

// The PCD replay's camera mounting from the flags; none: found from the floor.
absl::StatusOr<std::optional<semap::CameraPose>> CameraMount(const Args& args) {
  absl::StatusOr<std::optional<CameraHeightAndTilt>> flags = CameraFlags(args);
  if (!flags.ok()) return flags.status();
  if (!*flags) return std::nullopt;
  return semap::replay::MountAt((*flags)->height_m, (*flags)->tilt_deg);
}

int RunPcd(const Args& args, Common common) {
  if (args.positional.size() != 2) return Usage("pcd needs exactly one DIR");
  const std::string directory = args.positional[1];
  semap::replay::PcdReplayOptions options;
  absl::StatusOr<std::optional<semap::CameraPose>> mount = CameraMount(args);
  if (!mount.ok()) return Usage(std::string(mount.status().message()));
  options.mount = *mount;
  if (args.values.contains("interval") && !ParseNumber(args.values.at("interval"), 0.001, 3600, options.frame_interval_s)) {
    return Usage("--interval must be 0.001 to 3600 seconds");
  }
  double repeat = 1;
  if (args.values.contains("repeat") && !ParseNumber(args.values.at("repeat"), 1, 1000, repeat)) {
    return Usage("--repeat must be 1 to 1000");
  }
  options.repeat = static_cast<int>(repeat);
  options.with_scan = !args.Has("camera-only");
  absl::StatusOr<std::vector<std::string>> files = semap::replay::ListPcdFrames(directory, options);
  if (!files.ok()) {
    std::cerr << "semap-agent: " << files.status().message() << "\n";
    return 2;
  }
  if (common.site.empty()) common.site = "pcd";
  std::cerr << "semap-agent: " << directory << ": " << files->size() << " PCD frames\n";
  auto reader = std::make_shared<semap::replay::PcdFrameReader>(std::move(*files), options);
  // The first frame is read before the server is asked for anything: a directory whose
  // first file cannot be a frame leaves no empty site behind.
  absl::StatusOr<semap::SensorFrame> first = *reader->Next();
  if (!first.ok()) {
    std::cerr << "semap-agent: " << first.status().message() << "\n";
    return 2;
  }
  auto pending = std::make_shared<std::optional<semap::SensorFrame>>(std::move(*first));
  auto failure = std::make_shared<absl::Status>();
  SessionSource source{SessionId(args, directory),
                       [reader, pending, failure]() -> std::optional<semap::SensorFrame> {
                         if (pending->has_value()) {
                           std::optional<semap::SensorFrame> frame = std::move(*pending);
                           pending->reset();
                           return frame;
                         }
                         std::optional<absl::StatusOr<semap::SensorFrame>> next = reader->Next();
                         if (!next) return std::nullopt;
                         if (!next->ok()) {
                           *failure = next->status();
                           return std::nullopt;
                         }
                         return std::move(**next);
                       },
                       reader->size(), nullptr};
  const int streamed = Stream(common, {source}, reader->size());
  if (!failure->ok()) {
    std::cerr << "semap-agent: stopped at a frame it cannot send: " << failure->message() << "\n";
    return 1;
  }
  if (reader->mount() && !options.mount) {
    const semap::CameraPose& m = *reader->mount();
    std::cerr << "semap-agent: from the floor it saw, the camera stood " << m.z << " m high, looking "
              << semap::replay::TiltDegrees(m) << " degrees down\n";
  }
  return streamed;
}

int RunRoom(const Args& args, Common common) {
  semap::sim::RoomScenario room;
  double v = 0;
  if (args.values.contains("frames") && ParseNumber(args.values.at("frames"), 1, 1e7, v)) room.frames = static_cast<int>(v);
  if (args.values.contains("width") && !ParseNumber(args.values.at("width"), 2.5, 100, room.width_m)) {
    return Usage("--width must be 2.5 to 100 metres");
  }
  if (args.values.contains("height") && !ParseNumber(args.values.at("height"), 2.5, 100, room.height_m)) {
    return Usage("--height must be 2.5 to 100 metres");
  }
  if (args.values.contains("seed")) {
    if (!ParseNumber(args.values.at("seed"), 0, 1e18, v)) return Usage("--seed must be a non-negative number");
    room.seed = static_cast<uint64_t>(v);
  }
  if (common.site.empty()) common.site = "room";
  const std::string session = args.Get("session", absl::StrCat("room-", room.seed));
  auto frames = std::make_shared<std::vector<semap::SensorFrame>>(semap::sim::RoomFrames(room, common.site, session));
  auto index = std::make_shared<std::size_t>(0);
  SessionSource source{session,
                       [frames, index]() -> std::optional<semap::SensorFrame> {
                         if (*index >= frames->size()) return std::nullopt;
                         return (*frames)[(*index)++];
                       },
                       frames->size(), nullptr};
  common.max_frames = 0;  // --frames is the room's own count
  return Stream(common, {source}, frames->size());
}

}  // namespace

int main(int argc, char** argv) {
  absl::StatusOr<Args> parsed = AgentFlags().Parse(std::vector<std::string>(argv + 1, argv + argc));
  if (!parsed.ok()) return Usage(std::string(parsed.status().message()));
  const Args& args = *parsed;
  if (args.help) {
    std::cout << AgentFlags().Help();
    return 0;
  }
  if (args.positional.empty()) return Usage("no source given (sim, replay FILE, pcd DIR or room)");
  Common common;
  common.server = args.Get("server", "");
  common.site = args.Get("site", "");
  common.rate = args.Get("rate", "realtime");
  double v = 0;
  if (common.rate != "realtime" && common.rate != "max" && !ParseNumber(common.rate, 0.1, 10000, v)) {
    return Usage("--rate must be realtime, max or a number of frames per second");
  }
  if (args.values.contains("frames")) {
    if (!ParseNumber(args.values.at("frames"), 0, 1e12, v)) return Usage("--frames must be a non-negative number");
    common.max_frames = static_cast<uint64_t>(v);
  }
  const std::string& source = args.positional[0];
  if (source == "sim" && args.positional.size() == 1) return RunSim(args, common);
  if (source == "replay") return RunReplay(args, common);
  if (source == "pcd") return RunPcd(args, common);
  if (source == "room" && args.positional.size() == 1) return RunRoom(args, common);
  return Usage("unknown source or extra arguments: " + source);
}
