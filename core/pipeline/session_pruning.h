#ifndef SEMAP_CORE_PIPELINE_SESSION_PRUNING_H_
#define SEMAP_CORE_PIPELINE_SESSION_PRUNING_H_

#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/pipeline/session_record.h"

namespace semap {

// How long a site remembers its sessions. A session's record is what lets its robot
// resume it (its last sequence, its odometry's place in the map); the session ids are
// the clients', so without a bound a site would keep and reload a record per run for ever.
struct SessionPruneOptions {
  double max_age_s = 90 * 24 * 3600.0;  // since its last accepted frame
  std::size_t max_count = 10000;        // per site; the least recently fed go first
};

// The sessions to forget: those last fed longer than max_age_s before `now`, and beyond
// max_count the least recently fed. Sessions in `live` (holding perception state: fed
// lately, or with tracks open) are never chosen, and count towards max_count.
std::vector<std::string> SessionsToForget(const std::map<std::string, SessionRecord>& sessions,
                                          const std::set<std::string>& live, const SessionPruneOptions& options,
                                          double now);

}  // namespace semap

#endif  // SEMAP_CORE_PIPELINE_SESSION_PRUNING_H_
