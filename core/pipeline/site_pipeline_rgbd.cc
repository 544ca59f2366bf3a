// The RGB-D steps of SitePipeline::ProcessFrame (thesis 3.3.2 and 5.3): camera frames go
// to the worker; the views it describes join the laser tracks of the things they show.

#include <algorithm>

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
  if (!frame.rgbd || options_.rgbd_rate_hz <= 0.0 || result.placement == Placement::kNotLocalised) return;
  if (frame.timestamp - perception.last_rgbd_time < 1.0 / options_.rgbd_rate_hz) return;
  perception.last_rgbd_time = frame.timestamp;
  rgbd_worker_.Submit({{frame.session_id, frame.sequence, frame.timestamp, result.map_from_robot}, *frame.rgbd});
}

void SitePipeline::AttachRgbdViews(FrameResult& result) {
  for (const RgbdWorker::Done& done : rgbd_worker_.TakeDone()) {
    auto it = perception_.find(done.stamp.session_id);
    if (it == perception_.end()) continue;  // the session was forgotten meanwhile
    for (const DescribedRgbdView& view : done.views) AttachRgbdView(it->second, done, view, result);
  }
}

void SitePipeline::AttachRgbdView(SessionPerception& perception, const RgbdWorker::Done& done,
                                  const DescribedRgbdView& view, FrameResult& result) {
  Detection detection{DetectionSource::kRgbd, {}, done.stamp.map_from_robot * view.centroid};
  detection.points.reserve(view.footprint.size());
  for (const Eigen::Vector2d& p : view.footprint) detection.points.push_back(done.stamp.map_from_robot * p);
  if (!MostlyOnKnownFree(detection.points)) return;  // furniture, a wall's foot: the map's
  const uint64_t track = perception.tracker.Attach(detection, done.stamp.time);
  if (track == 0) return;
  perception.modeller.AddView(track, rgbd_vocabulary_.Learn(view.descriptors), view.centroid, TrackModeller::kRgbdSensor);
  result.detections.push_back({std::move(detection), track});
}

}  // namespace semap
