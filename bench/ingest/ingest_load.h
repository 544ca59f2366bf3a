#ifndef SEMAP_BENCH_INGEST_INGEST_LOAD_H_
#define SEMAP_BENCH_INGEST_INGEST_LOAD_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "bench/ingest/recorded_fleet.h"
#include "client/semap_client.h"

namespace semap::bench {

struct LoadOptions {
  int robots = 25;
  int sites = 5;            // robot i streams to site i % sites
  double seconds = 60.0;    // of streaming, after the sites are mapped
  double rate_hz = 40.0;    // per robot; 0: each as fast as its stream takes frames (HTTP/2 flow control)
  double warmup_s = 10.0;   // left out of the sustained figures (sessions still localising)
  // Paced robots' scanners fire at independent instants, as real robots' clocks do: each
  // robot's frames are due at its own offset within the period, drawn from this seed. With
  // aligned_phases every robot's frame is due at the same instant, the worst case: the
  // whole fleet's frames arrive as one burst each period.
  bool aligned_phases = false;
  uint64_t phase_seed = 1;
};

// What the robots saw. Latency: from when a frame was due (paced) or handed to gRPC (as
// fast as possible) to its FrameAccepted. The sustained figures cover the warm-up's end
// to when the robots stop sending.
struct LoadReport {
  uint64_t frames_sent = 0;
  uint64_t frames_accepted = 0;
  uint64_t frames_rejected = 0;
  double seconds = 0.0;                 // from the first frame to the last robot's end
  uint64_t frames_after_warmup = 0;     // acknowledged after the warm-up
  double sustained_frames_per_s = 0.0;  // ... per second
  double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  // after the warm-up
  // Over the second half of the streaming only: what is left once the sessions' search
  // at the start and the backlog it leaves are over.
  double late_p50_ms = 0.0, late_p99_ms = 0.0;
  // How the robots' streams ended, by status code name: "OK" for those that ran out of
  // time, anything else says why the server ended them (RESOURCE_EXHAUSTED when shed).
  std::map<std::string, int> stream_endings;
  // Read back after the load: robots whose server-reported durable_sequence is ahead of
  // what their site holds for their session (acknowledged as stored, then lost).
  int robots_checked = 0;
  int robots_behind_acknowledged = 0;
  std::string check_error;  // why the check could not be made, if it could not
};

// One line a second while the load runs.
struct LoadProgress {
  double elapsed_s = 0.0;
  double frames_per_s = 0.0;  // acknowledged in the last second
  double p99_ms = 0.0;        // of the frames acknowledged in the last second
};

// Creates the sites (bench-0, bench-1, ...) unless they exist and maps each with the
// fleet's first day, all sites at once.
absl::Status MapSites(const std::string& address, const RecordedFleet& fleet, int sites);

// Streams the robots against the mapped sites for options.seconds.
LoadReport RunLoad(const std::string& address, const RecordedFleet& fleet, const LoadOptions& options,
                   const std::function<void(const LoadProgress&)>& progress);

}  // namespace semap::bench

#endif  // SEMAP_BENCH_INGEST_INGEST_LOAD_H_
