#include "server/ingest_service.h"

#include <algorithm>
#include <iostream>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "server/conversions.h"

namespace semap::server {
namespace {

v1::PerceptionEvent Rejection(uint64_t sequence, const absl::Status& status) {
  v1::PerceptionEvent event;
  v1::FrameRejected* rejected = event.mutable_frame_rejected();
  rejected->set_sequence(sequence);
  rejected->set_code(static_cast<int32_t>(status.code()));
  rejected->set_reason(std::string(status.message()));
  return event;
}

// What a frame caused, after its FrameAccepted: the tracks it started, its detections
// (each on a track announced by then), and the tracks that ended.
std::vector<v1::PerceptionEvent> Perceptions(const FrameResult& frame,
                                             const std::map<ObjectId, std::string>& labels) {
  auto label_of = [&](ObjectId id) {
    auto it = labels.find(id);
    return it == labels.end() ? std::string() : it->second;
  };
  std::vector<v1::PerceptionEvent> events;
  for (uint64_t id : frame.tracks_started) {
    v1::PerceptionEvent event;
    event.mutable_track_started()->set_track_id(id);
    event.mutable_track_started()->set_sequence(frame.sequence);
    events.push_back(std::move(event));
  }
  for (const FrameDetection& d : frame.detections) {
    v1::PerceptionEvent event;
    v1::Detection* detection = event.mutable_detection();
    detection->set_sequence(frame.sequence);
    detection->set_source(DetectionSourceName(d.detection.source));
    for (const Eigen::Vector2d& p : d.detection.points) {
      v1::Point2D* point = detection->add_points();
      point->set_x(p.x());
      point->set_y(p.y());
    }
    detection->mutable_centroid()->set_x(d.detection.centroid.x());
    detection->mutable_centroid()->set_y(d.detection.centroid.y());
    detection->set_track_id(d.track_id);
    events.push_back(std::move(event));
  }
  for (const Track& track : frame.tracks_ended) {
    v1::PerceptionEvent event;
    event.mutable_track_ended()->set_track_id(track.id);
    event.mutable_track_ended()->set_sequence(frame.sequence);
    event.mutable_track_ended()->set_views(static_cast<uint32_t>(track.views.size()));
    for (const TrackModel& model : frame.models_ended) {
      if (model.track_id != track.id) continue;
      event.mutable_track_ended()->set_model_views(static_cast<uint32_t>(model.views));
      event.mutable_track_ended()->set_model_nodes(static_cast<uint32_t>(model.graph.nodes().size()));
      event.mutable_track_ended()->set_model_edges(static_cast<uint32_t>(model.graph.edges().size()));
    }
    events.push_back(std::move(event));
  }
  for (const ProvisionalRecognition& p : frame.provisional) {
    v1::PerceptionEvent event;
    v1::Recognition* r = event.mutable_recognition();
    r->set_track_id(p.track_id);
    r->set_object_id(p.object);
    r->set_recognised_object_id(p.object);
    r->set_score(p.score);
    r->set_provisional(true);
    r->set_views(static_cast<uint32_t>(p.views));
    r->set_label(label_of(p.object));
    events.push_back(std::move(event));
  }
  // After the track ends, what learning made of it.
  for (const LearnedTrack& learned : frame.learned) {
    v1::PerceptionEvent event;
    v1::Recognition* r = event.mutable_recognition();
    r->set_track_id(learned.track_id);
    r->set_object_id(learned.object.object);
    r->set_score(learned.object.score);
    r->set_is_new(std::any_of(learned.object.events.begin(), learned.object.events.end(), [&](const ObjectEvent& e) {
      return e.kind == ObjectEvent::Kind::kNew && e.object == learned.object.object;
    }));
    r->set_recognised_object_id(learned.object.recognised);
    r->set_kept(learned.learned.kept);
    r->set_cluster_id(learned.learned.cluster);
    r->set_rule(ObjectMemory::JoinRuleName(learned.object.rule));
    for (const ObjectMemory::Candidate& c : learned.object.candidates) {
      v1::RecognitionCandidate* candidate = r->add_candidates();
      candidate->set_object_id(c.object);
      candidate->set_likeness(c.likeness);
      candidate->set_where_it_was(c.where_it_was);
      candidate->set_colour_likeness(c.colour_likeness);
    }
    r->set_label(label_of(learned.object.object));
    events.push_back(std::move(event));
  }
  return events;
}

v1::PerceptionEvent Acceptance(const IngestResult& result) {
  v1::PerceptionEvent event;
  v1::FrameAccepted* accepted = event.mutable_frame_accepted();
  accepted->set_sequence(result.frame.sequence);
  switch (result.frame.placement) {
    case Placement::kOdometryAsMapFrame:
      accepted->set_source(v1::LOCALISATION_SOURCE_ODOMETRY_AS_MAP_FRAME);
      *accepted->mutable_map_pose() = ToProto(result.frame.map_from_robot);
      break;
    case Placement::kLocalised:
      accepted->set_source(v1::LOCALISATION_SOURCE_LOCALISED);
      *accepted->mutable_map_pose() = ToProto(result.frame.map_from_robot);
      break;
    case Placement::kNotLocalised:
      accepted->set_source(v1::LOCALISATION_SOURCE_NOT_LOCALISED);
      break;
  }
  accepted->set_confidence(result.frame.confidence);
  accepted->set_durable_sequence(result.durable_sequence);
  return event;
}

// What a stream has fed, and the first failure to store it.
struct Fed {
  std::set<std::string> sites;
  std::set<std::pair<std::string, std::string>> sessions;  // site, session
  absl::Status storage;
  void Failed(const absl::Status& status) {
    if (storage.ok()) storage = status;
  }
};

// A stream's end is its sessions' end: their open tracks end and are learned, and the
// robot, still reading, is told what became of them.
void EndSessions(SiteRegistry& registry, Fed& fed, grpc::ServerReaderWriter<v1::PerceptionEvent, v1::SensorFrame>& stream) {
  for (const auto& [site, session] : fed.sessions) {
    absl::StatusOr<IngestResult> ended = registry.EndSessionTracks(site, session);
    if (!ended.ok()) {
      std::cerr << "semap-server: ending the tracks of session '" << session << "' failed: " << ended.status()
                << "\n";
      continue;
    }
    if (!ended->storage.ok()) fed.Failed(ended->storage);
    for (const v1::PerceptionEvent& e : Perceptions(ended->frame, ended->labels)) {
      if (!stream.Write(e)) break;
    }
  }
}

// A store that failed ends the stream so that the robot keeps what it sent: everything
// after durable_sequence, to send again once the server can store it.
grpc::Status StorageFailure(const absl::Status& failure) {
  return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                      absl::StrCat("semap-server could not store what this stream sent (", failure.message(),
                                   "); frames after the last FrameAccepted.durable_sequence are not durable: keep "
                                   "them and resume after durable_sequence"));
}

// One frame of a stream: converted, ingested, answered.
std::vector<v1::PerceptionEvent> HandleFrame(SiteRegistry& registry, const v1::SensorFrame& wire, Fed& fed) {
  std::vector<v1::PerceptionEvent> events;
  absl::StatusOr<SensorFrame> frame = FromProto(wire);
  if (!frame.ok()) {
    registry.CountUnreadableFrame(wire.site_id(), wire.session_id());
    events.push_back(Rejection(wire.sequence(), frame.status()));
    return events;
  }
  absl::StatusOr<IngestResult> result = registry.Ingest(*frame);
  if (!result.ok()) {
    events.push_back(Rejection(wire.sequence(), result.status()));
    return events;
  }
  fed.sites.insert(frame->site_id);
  fed.sessions.emplace(frame->site_id, frame->session_id);
  if (!result->storage.ok()) fed.Failed(result->storage);
  events.push_back(Acceptance(*result));
  for (v1::PerceptionEvent& e : Perceptions(result->frame, result->labels)) events.push_back(std::move(e));
  return events;
}

}  // namespace

grpc::Status IngestService::StreamFrames(
    grpc::ServerContext* context, grpc::ServerReaderWriter<v1::PerceptionEvent, v1::SensorFrame>* stream) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kIngest); !denied.ok()) return denied;
  const std::optional<StreamSlots::Held> slot = slots_.Take();
  if (!slot) return AllStreamsTaken(slots_.max());
  Fed fed;
  v1::SensorFrame wire;
  while (!stopping_ && stream->Read(&wire)) {
    bool written = true;
    for (const v1::PerceptionEvent& event : HandleFrame(registry_, wire, fed)) written = written && stream->Write(event);
    if (!written) break;           // the robot went away
    if (!fed.storage.ok()) break;  // the robot must know at once that it has to keep its frames
  }
  EndSessions(registry_, fed, *stream);
  // What a finished stream sent is stored before the call ends, so a robot that saw its
  // stream close cleanly can rely on it.
  for (const std::string& site : fed.sites) {
    if (absl::Status s = registry_.Flush(site); !s.ok()) {
      std::cerr << "semap-server: storing site '" << site << "' at stream end failed: " << s << "\n";
      fed.Failed(s);
    }
  }
  if (!fed.storage.ok()) return StorageFailure(fed.storage);
  if (stopping_) {
    return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                        "semap-server is shutting down; reconnect and resume after durable_sequence");
  }
  if (context->IsCancelled()) return grpc::Status::CANCELLED;
  return grpc::Status::OK;
}

}  // namespace semap::server
