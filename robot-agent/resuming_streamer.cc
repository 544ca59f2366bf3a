#include "robot-agent/resuming_streamer.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "robot-agent/kept_frames.h"

namespace semap::agent {
namespace {

// Worth waiting for: the server went away or is restarting.
bool IsTransient(const absl::Status& status) {
  return absl::IsUnavailable(status) || absl::IsCancelled(status) || absl::IsDeadlineExceeded(status) ||
         absl::IsAborted(status);
}

// Where the session resumes, once the server answers again (ResumeFrom its stored
// sequence: not the last it accepted, which it may hold in memory only after a store
// that failed); 0 when the server lists nothing of the session.
absl::StatusOr<uint64_t> StoredResumePoint(client::SemapClient& client, const std::string& site_id,
                                           const std::string& session_id, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  absl::Status last;
  while (std::chrono::steady_clock::now() < deadline) {
    absl::StatusOr<v1::MapInfo> info = client.GetMap(site_id, session_id);
    if (info.ok()) {
      for (const v1::SessionInfo& s : info->sessions()) {
        if (s.session_id() == session_id) return ResumeFrom(s.durable_sequence(), s.replay_from());
      }
      return 0;
    }
    last = info.status();
    if (!IsTransient(last)) return last;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  return absl::UnavailableError(absl::StrCat("the server did not come back within ", timeout_s, " s: ", last.message()));
}

}  // namespace

SessionStreamSummary StreamSession(client::SemapClient& client, const std::string& site_id,
                                   const std::string& session_id,
                                   const std::function<std::optional<v1::SensorFrame>()>& source,
                                   const std::function<void(const v1::PerceptionEvent&)>& on_event,
                                   const SessionStreamOptions& options) {
  SessionStreamSummary summary;
  KeptFrames kept(options.max_replay_bytes);  // sent, and maybe needed again
  std::deque<v1::SensorFrame> resend;         // frames to send again before new ones
  bool source_done = false;
  for (;;) {
    auto next = [&]() -> std::optional<v1::SensorFrame> {
      std::optional<v1::SensorFrame> frame;
      if (!resend.empty()) {
        frame = std::move(resend.front());
        resend.pop_front();
      } else if (!source_done) {
        frame = source();
        if (!frame) source_done = true;
        else ++summary.frames_from_source;
      }
      if (frame) kept.Add(*frame);
      return frame;
    };
    auto handle = [&](const v1::PerceptionEvent& event) {
      if (event.has_frame_accepted()) {
        kept.Acknowledged(event.frame_accepted());
        summary.frames_replayed += event.frame_accepted().replayed();
      }
      if (on_event) on_event(event);
    };
    const client::StreamSummary pass = client::StreamFrames(*client.channel(), next, handle);
    summary.frames_sent += pass.frames_sent;
    summary.frames_accepted += pass.frames_accepted;
    summary.frames_rejected += pass.frames_rejected;
    summary.events_received += pass.events_received;
    if (pass.status.ok() && source_done && resend.empty()) {
      summary.status = absl::OkStatus();
      return summary;
    }
    if (!pass.status.ok() && !IsTransient(pass.status)) {
      summary.status = pass.status;
      return summary;
    }
    // The connection was lost: find out what survived and send the rest again.
    absl::StatusOr<uint64_t> resume_from =
        StoredResumePoint(client, site_id, session_id, options.reconnect_timeout_s);
    if (!resume_from.ok()) {
      summary.status = resume_from.status();
      return summary;
    }
    ++summary.reconnects;
    // A session the server does not list (its record was forgotten, or never stored): the
    // frames it had acknowledged as stored are not sent again, lest they be mapped twice.
    if (*resume_from == 0) *resume_from = kept.last_durable() + 1;
    std::deque<v1::SensorFrame> again = kept.TakeFrom(*resume_from);
    for (v1::SensorFrame& f : resend) {
      if (f.sequence() >= *resume_from) again.push_back(std::move(f));
    }
    resend = std::move(again);
  }
}

}  // namespace semap::agent
