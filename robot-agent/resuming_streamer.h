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
  // Stored frames kept to be replayed after a restart (from FrameAccepted.replay_from) may
  // take this much; beyond it the oldest stored ones are dropped (a restart then cuts the
  // tracks they began). Frames not yet stored are kept whatever they take.
  std::size_t max_replay_bytes = std::size_t{256} << 20;
};

struct SessionStreamSummary {
  uint64_t frames_from_source = 0;
  uint64_t frames_sent = 0;  // including frames sent again after a reconnect
  uint64_t frames_accepted = 0;
  uint64_t frames_rejected = 0;
  uint64_t frames_replayed = 0;  // accepted as replayed: stored before a restart, perceived again
  uint64_t events_received = 0;
  int reconnects = 0;
  absl::Status status;  // OK, or why the session could not be completed
};

// Streams one session's frames (in sequence order) to `site`, surviving server restarts:
// frames are kept until the server reports them durably stored and no open track began at
// them (FrameAccepted.replay_from), and after a lost connection the agent waits for the
// server, asks it where to resume (Maps.GetMap: the stored sequence and the frame to replay
// from), and sends its kept frames again from there, so that the tracks the restart cut are
// rebuilt.
SessionStreamSummary StreamSession(client::SemapClient& client, const std::string& site_id,
                                   const std::string& session_id,
                                   const std::function<std::optional<v1::SensorFrame>()>& source,
                                   const std::function<void(const v1::PerceptionEvent&)>& on_event,
                                   const SessionStreamOptions& options = {});

}  // namespace semap::agent

#endif  // SEMAP_ROBOT_AGENT_RESUMING_STREAMER_H_
