#include "bench/ingest/process_stats.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

namespace semap::bench {

std::optional<ProcessStats> ReadProcessStats(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream stat(dir + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  // The command name is in parentheses and may hold spaces: fields count from after it.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; fields >> field; ++i) {  // field 3 is the state
    if (i == 14) utime = std::stod(field);
    if (i == 15) {
      stime = std::stod(field);
      break;
    }
  }
  ProcessStats stats;
  stats.cpu_s = (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  std::ifstream status(dir + "/status");
  while (std::getline(status, line)) {
    std::istringstream words(line);
    std::string key;
    double kb = 0;
    words >> key >> kb;
    if (key == "VmRSS:") stats.rss_mb = kb / 1024.0;
    if (key == "VmHWM:") stats.peak_rss_mb = kb / 1024.0;
  }
  return stats;
}

}  // namespace semap::bench
