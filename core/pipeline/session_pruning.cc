#include "core/pipeline/session_pruning.h"

#include <algorithm>

namespace semap {

std::vector<std::string> SessionsToForget(const std::map<std::string, SessionRecord>& sessions,
                                          const std::set<std::string>& live, const SessionPruneOptions& options,
                                          double now) {
  std::vector<const SessionRecord*> kept, forgotten;
  for (const auto& [id, session] : sessions) {
    if (live.contains(id)) continue;
    (now - session.last_frame_at > options.max_age_s ? forgotten : kept).push_back(&session);
  }
  const std::size_t live_count = sessions.size() - kept.size() - forgotten.size();
  const std::size_t room = options.max_count > live_count ? options.max_count - live_count : 0;
  if (kept.size() > room) {
    // Most recently fed first; the tail beyond the room goes.
    std::sort(kept.begin(), kept.end(), [](const SessionRecord* a, const SessionRecord* b) {
      return a->last_frame_at != b->last_frame_at ? a->last_frame_at > b->last_frame_at : a->session_id < b->session_id;
    });
    forgotten.insert(forgotten.end(), kept.begin() + static_cast<std::ptrdiff_t>(room), kept.end());
  }
  std::vector<std::string> ids;
  ids.reserve(forgotten.size());
  for (const SessionRecord* session : forgotten) ids.push_back(session->session_id);
  return ids;
}

}  // namespace semap
