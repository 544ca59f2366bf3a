#ifndef SEMAP_ROBOT_AGENT_RESUMING_STREAMER_H_
#define SEMAP_ROBOT_AGENT_RESUMING_STREAMER_H_

#include <functional>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "client/semap_client.h"
#include "semap/v1/ingest.pb.h"

namespace semap::agent {

struct SessionStreamOptions {
  double reconnect_timeout_s = 30.0;  // give up when the server is away this long
};

struct SessionStreamSummary {
  uint64_t frames_from_source = 0;
  uint64_t frames_sent = 0;  // including frames sent again after a reconnect
  uint64_t frames_accepted = 0;
  uint64_t frames_rejected = 0;
  uint64_t events_received = 0;
  int reconnects = 0;
  absl::Status status;  // OK, or why the session could not be completed
};

// Streams one session's frames (in sequence order) to `site`, surviving server restarts:
// frames are kept until the server reports them durably stored, and after a lost
// connection the agent waits for the server, asks it which sequence it stored last
// (Maps.GetMap), and resumes right after it.
SessionStreamSummary StreamSession(client::SemapClient& client, const std::string& site_id,
                                   const std::string& session_id,
                                   const std::function<std::optional<v1::SensorFrame>()>& source,
                                   const std::function<void(const v1::PerceptionEvent&)>& on_event,
                                   const SessionStreamOptions& options = {});

}  // namespace semap::agent

#endif  // SEMAP_ROBOT_AGENT_RESUMING_STREAMER_H_
