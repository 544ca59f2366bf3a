#ifndef SEMAP_BENCH_INGEST_PROCESS_STATS_H_
#define SEMAP_BENCH_INGEST_PROCESS_STATS_H_

#include <sys/types.h>

#include <optional>

namespace semap::bench {

// What Linux's /proc says of a process: the CPU it has used (user + system, seconds) and
// its resident memory now and at its peak (VmRSS, VmHWM; megabytes).
struct ProcessStats {
  double cpu_s = 0.0;
  double rss_mb = 0.0;
  double peak_rss_mb = 0.0;
};

// Nothing when the process is gone or /proc cannot be read.
std::optional<ProcessStats> ReadProcessStats(pid_t pid);

}  // namespace semap::bench

#endif  // SEMAP_BENCH_INGEST_PROCESS_STATS_H_
