#ifndef SEMAP_BENCH_INGEST_RECORDED_FLEET_H_
#define SEMAP_BENCH_INGEST_RECORDED_FLEET_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "semap/v1/ingest.pb.h"

namespace semap::bench {

// Frames simulated before the load starts, so that producing them costs the load tool
// nothing: a world's first day, which maps each site, and its second day, which every
// robot of a site replays (each as a session of its own, starting at its own point of the
// tour). Exact odometry in the dock's frame; each robot's session is still localised from
// scratch, since the server is not told where the robot starts.
struct RecordedFleet {
  std::vector<v1::SensorFrame> mapping_day;
  std::vector<v1::SensorFrame> touring_day;
};

struct FleetOptions {
  std::string world = "house";
  double laser_rate_hz = 40.0;
  uint64_t seed = 1;
};

absl::StatusOr<RecordedFleet> RecordFleet(const FleetOptions& options);

}  // namespace semap::bench

#endif  // SEMAP_BENCH_INGEST_RECORDED_FLEET_H_
