#include "core/pipeline/site_pipeline.h"

#include <utility>

#include "absl/strings/str_cat.h"

namespace semap {

SitePipeline::SitePipeline(std::string site_id, const Options& options)
    : site_id_(std::move(site_id)), options_(options), grid_(options.grid) {}

void SitePipeline::CountRejection(const std::string& session_id) {
  auto it = sessions_.find(session_id);
  if (it == sessions_.end()) return;  // a session starts with its first accepted frame
  ++it->second.frames_rejected;
  dirty_sessions_.insert(session_id);
}

absl::StatusOr<FrameResult> SitePipeline::ProcessFrame(const SensorFrame& frame, double now) {
  auto session_it = sessions_.find(frame.session_id);
  auto reject = [&](absl::Status status) {
    CountRejection(frame.session_id);
    return status;
  };

  if (absl::Status valid = ValidateFrame(frame, options_.limits); !valid.ok()) return reject(valid);
  if (frame.site_id != site_id_) {
    return reject(absl::InvalidArgumentError(
        absl::StrCat("site_id is '", frame.site_id, "' but this stream feeds site '", site_id_, "'")));
  }
  if (session_it != sessions_.end()) {
    const SessionRecord& session = session_it->second;
    if (frame.sequence <= session.last_sequence) {
      return reject(absl::AlreadyExistsError(
          absl::StrCat("sequence ", frame.sequence, " is not after the last accepted sequence ",
                       session.last_sequence, " of session '", frame.session_id, "'")));
    }
    if (frame.timestamp < session.last_timestamp) {
      return reject(absl::InvalidArgumentError(
          absl::StrCat("timestamp ", frame.timestamp, " is before the previous frame's ",
                       session.last_timestamp, "; time must not go backwards within a session")));
    }
  }

  // Until the localiser exists, the odometry frame is the map frame.
  const Pose2 map_from_robot = frame.odometry;
  grid_.InsertScan(map_from_robot, frame.scan);

  if (session_it == sessions_.end()) {
    SessionRecord fresh;
    fresh.session_id = frame.session_id;
    fresh.robot_id = frame.robot_id;
    fresh.started_at = now;
    session_it = sessions_.emplace(frame.session_id, std::move(fresh)).first;
  }
  SessionRecord& session = session_it->second;
  ++session.frames_accepted;
  session.last_sequence = frame.sequence;
  session.last_timestamp = frame.timestamp;
  session.last_frame_at = now;
  dirty_sessions_.insert(frame.session_id);
  return FrameResult{frame.sequence, map_from_robot, Placement::kOdometryAsMapFrame};
}

void SitePipeline::RestoreSession(const SessionRecord& session) {
  sessions_[session.session_id] = session;
}

std::vector<SessionRecord> SitePipeline::DirtySessions() const {
  std::vector<SessionRecord> changed;
  for (const std::string& id : dirty_sessions_) changed.push_back(sessions_.at(id));
  return changed;
}

}  // namespace semap
