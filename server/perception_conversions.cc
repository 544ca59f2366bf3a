#include "server/perception_conversions.h"

#include <algorithm>

#include "server/conversions.h"

namespace semap::server {

v1::PerceptionEvent Rejection(uint64_t sequence, const absl::Status& status) {
  v1::PerceptionEvent event;
  v1::FrameRejected* rejected = event.mutable_frame_rejected();
  rejected->set_sequence(sequence);
  rejected->set_code(static_cast<int32_t>(status.code()));
  rejected->set_reason(std::string(status.message()));
  return event;
}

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

namespace {

void SetRobotPoseCheck(const RobotPoseVerdict& verdict, v1::FrameAccepted& accepted) {
  switch (verdict.agreement) {
    case RobotPoseAgreement::kUnchecked:
      accepted.set_robot_pose_check(v1::ROBOT_POSE_UNCHECKED);
      break;
    case RobotPoseAgreement::kAgrees:
      accepted.set_robot_pose_check(v1::ROBOT_POSE_AGREES);
      break;
    case RobotPoseAgreement::kDisagrees:
      accepted.set_robot_pose_check(v1::ROBOT_POSE_DISAGREES);
      *accepted.mutable_scan_fits_pose() = ToProto(verdict.scan_fits);
      break;
    case RobotPoseAgreement::kUnconfirmed:
      accepted.set_robot_pose_check(v1::ROBOT_POSE_UNCONFIRMED);
      break;
  }
}

}  // namespace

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
    case Placement::kRobotPose:
      accepted->set_source(v1::LOCALISATION_SOURCE_ROBOT);
      *accepted->mutable_map_pose() = ToProto(result.frame.map_from_robot);
      SetRobotPoseCheck(result.frame.robot_pose, *accepted);
      break;
  }
  accepted->set_confidence(result.frame.confidence);
  accepted->set_durable_sequence(result.durable.sequence);
  accepted->set_replay_from(result.durable.replay_from);
  accepted->set_replayed(result.frame.replayed);
  return event;
}

}  // namespace semap::server
