// semap-bench-ingest: a fleet of simulated robots streaming to a real semap-server on
// loopback, from frames simulated beforehand; it reports sustained acknowledged frames
// per second, acknowledgement latency, and the server's CPU per frame and memory.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "bench/ingest/ingest_load.h"
#include "bench/ingest/process_stats.h"
#include "eval/server_child.h"
#include "flags/flag_set.h"

namespace {

const semap::flags::FlagSet& Flags() {
  static const semap::flags::FlagSet* const kFlags = [] {
    auto* f = new semap::flags::FlagSet(
        "usage: semap-bench-ingest [options]\n\n"
        "Streams N simulated robots on M sites to a semap-server and measures it. The frames are\n"
        "simulated first (a world's first day maps each site; every robot replays the second day\n"
        "from its own point of the tour, as its own session, localised by the server from\n"
        "scratch), so that the load itself costs little. Without --server it starts a\n"
        "semap-server of its own on a fresh database and also reports the server's CPU per\n"
        "frame and its memory.\n");
    f->Section("options")
        .Add({"robots", "N", "robots streaming at once", "25"})
        .Add({"sites", "M", "sites; robot i streams to site bench-(i mod M)", "5"})
        .Add({"seconds", "S", "how long the robots stream", "60"})
        .Add({"rate", "HZ|max", "frames a second per robot, or each as fast as its stream takes them\n"
                                "(HTTP/2 flow control); paced latency counts from when a frame was due", "40"})
        .Add({"phases", "spread|aligned", "spread: each paced robot's frames are due at its own instant within the\n"
                                            "period (drawn from --seed), as independent robots' scanners fire;\n"
                                            "aligned: all robots' frames are due at once, one burst a period", "spread"})
        .Add({"warmup", "S", "seconds left out of the sustained figures (sessions localising)", "10"})
        .Add({"world", "NAME", "the simulated world (house, office, hall, corridor, lab)", "house"})
        .Add({"seed", "N", "the simulation's seed (it also draws the robots' phases)", "1"})
        .Add({"server", "HOST:PORT", "a running server to load (sites bench-0... are made if missing)", ""})
        .Add({"server-binary", "PATH", "the semap-server to start (empty: the one built beside this tool)", ""})
        .Add({"help", "", "show this text", ""});
    return f;
  }();
  return *kFlags;
}

int Usage(const std::string& why) {
  std::cerr << "semap-bench-ingest: " << why << "\n\n" << Flags().Help();
  return 2;
}

// A number flag within [min, max], or nothing (and the caller reports it).
std::optional<double> NumberFlag(const semap::flags::ParsedFlags& args, const std::string& name, double fallback,
                                 double min, double max) {
  double value = fallback;
  if (args.values.contains(name) && !absl::SimpleAtod(args.values.at(name), &value)) return std::nullopt;
  if (!(value >= min && value <= max)) return std::nullopt;
  return value;
}

std::optional<semap::bench::LoadOptions> LoadOptionsFrom(const semap::flags::ParsedFlags& args) {
  semap::bench::LoadOptions options;
  const auto robots = NumberFlag(args, "robots", 25, 1, 10000), sites = NumberFlag(args, "sites", 5, 1, 1000);
  const auto seconds = NumberFlag(args, "seconds", 60, 1, 86400), warmup = NumberFlag(args, "warmup", 10, 0, 86400);
  const bool as_fast = args.Get("rate", "40") == "max";
  const auto rate = as_fast ? std::optional<double>(0.0) : NumberFlag(args, "rate", 40, 0.1, 1000);
  const std::string phases = args.Get("phases", "spread");
  const auto seed = NumberFlag(args, "seed", 1, 0, 1e15);
  if (!robots || !sites || !seconds || !warmup || !rate || !seed) return std::nullopt;
  if (phases != "spread" && phases != "aligned") return std::nullopt;
  options.aligned_phases = phases == "aligned";
  options.phase_seed = static_cast<uint64_t>(*seed);
  options.robots = static_cast<int>(*robots);
  options.sites = static_cast<int>(std::min(*sites, *robots));
  options.seconds = *seconds;
  options.warmup_s = std::round(std::min(*warmup, *seconds / 2));  // whole seconds: progress ticks
  options.rate_hz = *rate;
  return options;
}

// `before`: the server's figures when the warm-up ended.
void PrintReport(const semap::bench::LoadReport& report, const semap::bench::LoadOptions& options,
                 const std::optional<semap::bench::ProcessStats>& before,
                 const std::optional<semap::bench::ProcessStats>& after) {
  std::cout << absl::StrFormat("robots %d on %d sites, %.0f s at %s\n", options.robots, options.sites, options.seconds,
                               options.rate_hz > 0 ? absl::StrCat(options.rate_hz, " Hz each, phases ",
                                                                  options.aligned_phases ? "aligned" : "spread")
                                                   : "max");
  std::cout << absl::StrFormat("frames: %d sent, %d acknowledged, %d rejected\n", report.frames_sent,
                               report.frames_accepted, report.frames_rejected);
  std::cout << absl::StrFormat("sustained after %.0f s of warm-up: %.0f frames/s acknowledged; latency p50 %.1f ms, "
                               "p99 %.1f ms, max %.1f ms\n",
                               options.warmup_s, report.sustained_frames_per_s, report.p50_ms, report.p99_ms,
                               report.max_ms);
  std::cout << absl::StrFormat("second half (from %.0f s): latency p50 %.1f ms, p99 %.1f ms\n",
                               std::min(options.seconds, report.seconds) / 2, report.late_p50_ms, report.late_p99_ms);
  std::cout << "streams ended:";
  for (const auto& [code, count] : report.stream_endings) std::cout << " " << code << " " << count;
  std::cout << "\n";
  if (!report.check_error.empty()) {
    std::cout << "acknowledged frames could not be checked: " << report.check_error << "\n";
  } else {
    std::cout << absl::StrFormat("acknowledged as stored and then missing: %d of %d robots\n",
                                 report.robots_behind_acknowledged, report.robots_checked);
  }
  if (before && after && report.frames_after_warmup > 0) {
    const double cpu_s = after->cpu_s - before->cpu_s;
    std::cout << absl::StrFormat("server after the warm-up: %.2f ms of CPU per acknowledged frame (%.2f cores); RSS %.0f "
                                 "MB at the warm-up's end, %.0f MB at the end, peak %.0f MB\n",
                                 1e3 * cpu_s / static_cast<double>(report.frames_after_warmup),
                                 cpu_s / std::max(std::min(options.seconds, report.seconds) - options.warmup_s, 1e-9),
                                 before->rss_mb,
                                 after->rss_mb, after->peak_rss_mb);
  }
}

}  // namespace

int main(int argc, char** argv) {
  absl::StatusOr<semap::flags::ParsedFlags> parsed = Flags().Parse(std::vector<std::string>(argv + 1, argv + argc));
  if (!parsed.ok()) return Usage(std::string(parsed.status().message()));
  if (parsed->help) {
    std::cout << Flags().Help();
    return 0;
  }
  const std::optional<semap::bench::LoadOptions> options = LoadOptionsFrom(*parsed);
  if (!options) {
    return Usage("--robots, --sites, --seconds, --warmup, --rate and --seed need numbers in range, --phases spread or "
                 "aligned");
  }
  semap::bench::FleetOptions fleet_options;
  fleet_options.world = parsed->Get("world", "house");
  fleet_options.laser_rate_hz = options->rate_hz > 0 ? options->rate_hz : 40.0;
  fleet_options.seed = static_cast<uint64_t>(NumberFlag(*parsed, "seed", 1, 0, 1e15).value_or(1));
  std::cerr << "semap-bench-ingest: simulating " << fleet_options.world << " at " << fleet_options.laser_rate_hz
            << " Hz...\n";
  absl::StatusOr<semap::bench::RecordedFleet> fleet = semap::bench::RecordFleet(fleet_options);
  if (!fleet.ok()) return Usage(std::string(fleet.status().message()));

  std::unique_ptr<semap::eval::ServerChild> child;
  std::string address = parsed->Get("server", "");
  const std::string folder = std::filesystem::temp_directory_path() / absl::StrCat("semap-bench-ingest-", getpid());
  if (address.empty()) {
    std::filesystem::create_directories(folder);
    absl::StatusOr<std::unique_ptr<semap::eval::ServerChild>> started =
        semap::eval::ServerChild::Start(parsed->Get("server-binary", ""), folder);
    if (!started.ok()) return Usage(std::string(started.status().message()));
    child = *std::move(started);
    address = child->address();
  }
  std::cerr << "semap-bench-ingest: mapping " << options->sites << " sites with " << fleet->mapping_day.size()
            << " frames each on " << address << "...\n";
  if (absl::Status mapped = semap::bench::MapSites(address, *fleet, options->sites); !mapped.ok()) {
    std::cerr << "semap-bench-ingest: mapping failed: " << mapped << "\n";
    return 1;
  }
  const auto stats = [&] { return child ? semap::bench::ReadProcessStats(child->pid()) : std::nullopt; };
  std::optional<semap::bench::ProcessStats> at_warmup, at_end;
  if (options->warmup_s == 0) at_warmup = stats();
  const semap::bench::LoadReport report =
      semap::bench::RunLoad(address, *fleet, *options, [&](const semap::bench::LoadProgress& p) {
        const std::optional<semap::bench::ProcessStats> now = stats();
        if (std::lround(p.elapsed_s) == std::lround(options->warmup_s)) at_warmup = now;
        if (std::lround(p.elapsed_s) == std::lround(options->seconds)) at_end = now;  // the robots stop
        std::cerr << absl::StrFormat("t %3.0f s: %5.0f frames/s acknowledged, p99 %6.1f ms%s\n", p.elapsed_s,
                                     p.frames_per_s, p.p99_ms,
                                     now ? absl::StrFormat(", server RSS %.0f MB", now->rss_mb) : "");
      });
  PrintReport(report, *options, at_warmup, at_end ? at_end : stats());
  child.reset();
  std::filesystem::remove_all(folder);
  return 0;
}
