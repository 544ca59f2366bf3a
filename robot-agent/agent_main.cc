// semap-agent: streams a robot's frames to semap-server.

#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include <unistd.h>

#include "absl/strings/str_cat.h"
#include "client/semap_client.h"
#include "robot-agent/frame_to_proto.h"
#include "robot-agent/sim/room_scenario.h"

namespace {

constexpr char kUsage[] = R"(usage: semap-agent [--server HOST:PORT] SOURCE [options]

sources:
  room     a simulated robot looping inside an empty rectangular room (Hokuyo-like
           270 degree laser), the first end-to-end scenario

options:
  --server HOST:PORT   the server; default $SEMAP_SERVER, else 127.0.0.1:50051
  --site ID            the site to feed, created if missing           [room]
  --session ID         the session id                                 [room-<seed>]
  --frames N           frames to send                                 [12]
  --width M --height M the room's size in metres                      [6 x 4]
  --seed N             noise seed; the same seed sends the same frames [1]
  --rate HZ|max        send in real time at HZ, or as fast as the server accepts [max]
  --help               show this text
)";

int Usage(const std::string& problem) {
  std::cerr << "semap-agent: " << problem << "\n\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string server, site = "room", session, source;
  semap::sim::RoomScenario room;
  double rate_hz = 0.0;  // 0 = max
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (arg.rfind("--", 0) != 0) {
      if (!source.empty()) return Usage("unexpected argument " + arg);
      source = arg;
      continue;
    }
    if (i + 1 >= argc) return Usage(arg + " needs a value");
    const std::string value = argv[++i];
    auto number = [&](double min, double max, double& out) {
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || v < min || v > max) return false;
      out = v;
      return true;
    };
    double n = 0;
    if (arg == "--server") {
      server = value;
    } else if (arg == "--site") {
      site = value;
    } else if (arg == "--session") {
      session = value;
    } else if (arg == "--frames") {
      if (!number(1, 1e7, n)) return Usage("--frames must be 1 to 10000000");
      room.frames = static_cast<int>(n);
    } else if (arg == "--width") {
      if (!number(2.5, 100, room.width_m)) return Usage("--width must be 2.5 to 100 metres");
    } else if (arg == "--height") {
      if (!number(2.5, 100, room.height_m)) return Usage("--height must be 2.5 to 100 metres");
    } else if (arg == "--seed") {
      if (!number(0, 1e18, n)) return Usage("--seed must be a non-negative number");
      room.seed = static_cast<uint64_t>(n);
    } else if (arg == "--rate") {
      if (value != "max" && !number(0.1, 1000, rate_hz)) return Usage("--rate must be max or 0.1 to 1000 Hz");
    } else {
      return Usage("unknown option " + arg);
    }
  }
  if (source != "room") return Usage(source.empty() ? "no source given" : "unknown source " + source);
  if (session.empty()) session = absl::StrCat("room-", room.seed);

  semap::client::SemapClient client(semap::client::ResolveServerAddress(server));
  if (auto created = client.CreateMap(site, "simulated room", 0.0);
      !created.ok() && !absl::IsAlreadyExists(created.status())) {
    std::cerr << "semap-agent: cannot create site " << site << ": " << created.status() << "\n";
    return 1;
  }

  const std::vector<semap::SensorFrame> frames = semap::sim::RoomFrames(room, site, session);
  std::size_t next = 0;
  const auto start = std::chrono::steady_clock::now();
  auto source_fn = [&]() -> std::optional<semap::v1::SensorFrame> {
    if (next >= frames.size()) return std::nullopt;
    if (rate_hz > 0) {
      std::this_thread::sleep_until(start + std::chrono::duration<double>(next / rate_hz));
    }
    return semap::agent::ToProto(frames[next++]);
  };
  uint64_t accepted = 0, answered = 0;
  const bool tty = isatty(STDERR_FILENO) != 0;
  const std::size_t step = std::max<std::size_t>(1, frames.size() / 10);
  auto on_event = [&](const semap::v1::PerceptionEvent& event) {
    if (event.has_frame_accepted()) ++accepted, ++answered;
    if (event.has_frame_rejected()) {
      ++answered;
      std::cerr << (tty ? "\n" : "") << "semap-agent: frame " << event.frame_rejected().sequence()
                << " rejected: " << event.frame_rejected().reason() << "\n";
    }
    // A live counter on a terminal; in a log, a line every tenth of the run.
    if (tty) {
      std::cerr << "\rsemap-agent: " << accepted << "/" << frames.size() << " frames accepted" << std::flush;
    } else if (answered % step == 0 || answered == frames.size()) {
      std::cerr << "semap-agent: " << accepted << "/" << frames.size() << " frames accepted\n";
    }
  };
  const semap::client::StreamSummary summary = semap::client::StreamFrames(*client.channel(), source_fn, on_event);
  std::cerr << "\n";
  std::cout << "semap-agent: site " << site << " session " << session << ": " << summary.frames_sent
            << " frames sent, " << summary.frames_accepted << " accepted, " << summary.frames_rejected
            << " rejected, " << summary.events_received << " events received";
  if (!summary.status.ok()) std::cout << "; stream ended with " << summary.status;
  std::cout << "\n";
  return summary.status.ok() && summary.frames_rejected == 0 ? 0 : 1;
}
