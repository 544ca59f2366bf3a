// The RGB-D steps of SitePipeline::ProcessFrame (thesis 3.3.2 and 5.3): camera frames go
// to the worker; the views it describes join the laser tracks of the things they show,
// or, of things the laser cannot see (the mug on the table), camera tracks of their own.

#include <algorithm>
#include <set>

#include "core/pipeline/site_pipeline.h"

namespace semap {

std::vector<OnlineDictionary*> SitePipeline::dictionaries() {
  std::vector<OnlineDictionary*> all = vocabulary_.dictionaries();
  for (OnlineDictionary* d : rgbd_vocabulary_.dictionaries()) all.push_back(d);
  return all;
}

absl::Status SitePipeline::RestoreDictionary(OnlineDictionary dictionary) {
  if (rgbd_vocabulary_.Uses(dictionary.options().type)) return rgbd_vocabulary_.Restore(std::move(dictionary));
  return vocabulary_.Restore(std::move(dictionary));
}

void SitePipeline::SubmitRgbd(SessionPerception& perception, const SensorFrame& frame, const FrameResult& result) {
  if (!frame.rgbd || options_.rgbd_rate_hz <= 0.0 || !Perceives(result)) return;
  if (frame.timestamp - perception.last_rgbd_time < 1.0 / options_.rgbd_rate_hz) return;
  perception.last_rgbd_time = frame.timestamp;
  const bool with_laser = frame.scan.has_value();
  RgbdWorker::Job job{{frame.session_id, frame.sequence, frame.timestamp, result.map_from_robot, with_laser},
                      *frame.rgbd};
  // A camera-only robot's image is all its frame brings: it waits for the worker.
  if (!with_laser) return rgbd_worker_.Describe(std::move(job));
  rgbd_worker_.Submit(std::move(job));
}

void SitePipeline::AttachRgbdViews(SessionPerception& current, FrameResult& result) {
  for (RgbdWorker::Done& done : rgbd_worker_.TakeDone()) {
    auto it = perception_.find(done.stamp.session_id);
    if (it == perception_.end()) continue;  // the session was forgotten meanwhile
    it->second.rgbd_waiting.push_back(std::move(done));
  }
  for (const RgbdWorker::Done& done : current.rgbd_waiting) AttachRgbdFrame(current, done, result);
  current.rgbd_waiting.clear();
}

namespace {

Detection InMapFrame(const DescribedRgbdView& view, const Pose2& map_from_robot) {
  Detection detection{DetectionSource::kRgbd, {}, map_from_robot * view.centroid};
  detection.points.reserve(view.footprint.size());
  for (const Eigen::Vector2d& p : view.footprint) detection.points.push_back(map_from_robot * p);
  return detection;
}

}  // namespace

void SitePipeline::AttachRgbdFrame(SessionPerception& perception, const RgbdWorker::Done& done, FrameResult& result) {
  const Pose2& map_from_robot = done.stamp.map_from_robot;
  std::vector<Detection> own;  // for the camera's own tracks
  std::vector<const DescribedRgbdView*> own_views;
  std::vector<std::size_t> own_reported;  // where each is in result.detections
  std::set<uint64_t> described;  // tracks that got this frame's words
  auto join = [&](uint64_t track, const DescribedRgbdView& view) {
    perception.standings[track].Add(view.standing);
    if (!described.insert(track).second) return;  // one camera view of a track a frame
    perception.modeller.AddView(track, rgbd_vocabulary_.Learn(view.descriptors), view.centroid,
                                TrackModeller::kRgbdSensor);
  };
  for (const DescribedRgbdView& view : done.views) {
    Detection detection = InMapFrame(view, map_from_robot);
    const bool on_a_surface = view.standing.support == Support::kSurface;
    // Furniture, a wall's foot: the map's. What stands on a surface is not the surface
    // (taken out as the floor is), and a counter's top is over the map's occupied cells.
    if (!on_a_surface && !MostlyOffTheMap(detection.points, done.stamp.with_laser)) continue;
    // A thing on a table is no laser track's (the laser sweeps below the top), and a
    // frame without a scan has none of its own.
    const bool laser_sees_it = !on_a_surface && done.stamp.with_laser;
    if (const uint64_t track = laser_sees_it ? perception.tracker.Attach(detection, done.stamp.time) : 0) {
      join(track, view);
      result.detections.push_back({std::move(detection), track});
    } else if (on_a_surface || (!done.stamp.with_laser && view.standing.support == Support::kFloor)) {
      // Where the laser sees, its things are seen by the laser: a camera view of one on
      // the floor whose laser track has ended would make it two observations. A view
      // standing on nothing seen is a part of something (the edge of a table top, a chair
      // cut off by the image's edge).
      own.push_back(detection);
      own_views.push_back(&view);
      own_reported.push_back(result.detections.size());
      result.detections.push_back({std::move(detection), 0});
    }
  }
  Tracker::Update update = perception.camera_tracker.Process(own, map_from_robot, done.stamp.time, done.stamp.sequence);
  for (std::size_t i = 0; i < own.size(); ++i) {
    result.detections[own_reported[i]].track_id = update.assigned[i];
    join(update.assigned[i], *own_views[i]);
  }
  for (uint64_t id : update.started) result.tracks_started.push_back(id);
  for (Track& ended : update.ended) perception.camera_ended.push_back(std::move(ended));
}

std::vector<Track> SitePipeline::EndCameraTracks(SessionPerception& perception, const SensorFrame& frame) {
  std::vector<Track> ended = std::move(perception.camera_ended);
  perception.camera_ended.clear();
  // No detections: only the tracks not seen within the timeout end.
  for (Track& track : perception.camera_tracker.Process({}, Pose2{}, frame.timestamp, frame.sequence).ended) {
    ended.push_back(std::move(track));
  }
  return ended;
}

}  // namespace semap
