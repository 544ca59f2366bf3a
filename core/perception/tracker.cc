#include "core/perception/tracker.h"

#include <limits>

namespace semap {

std::string DetectionSourceName(DetectionSource source) {
  switch (source) {
    case DetectionSource::kNovelty: return "novelty";
    case DetectionSource::kSegmentation: return "segmentation";
    case DetectionSource::kRgbd: return "rgbd";
  }
  return "?";
}

Tracker::Update Tracker::Process(const std::vector<Detection>& detections, const Pose2& map_from_robot,
                                 double time, uint64_t sequence) {
  Update update;
  for (auto it = live_.begin(); it != live_.end();) {
    if (time - it->second.last_time > options_.timeout_s) {
      update.ended.push_back(std::move(it->second));
      it = live_.erase(it);
    } else {
      ++it;
    }
  }
  for (const Detection& d : detections) {
    Track* nearest = nullptr;
    double best = options_.max_distance_m;
    for (auto& [id, track] : live_) {
      const double distance = (track.centroid - d.centroid).norm();
      if (distance <= best) {
        best = distance;
        nearest = &track;
      }
    }
    if (!nearest) {
      const uint64_t id = next_id_++;
      nearest = &live_[id];
      nearest->id = id;
      update.started.push_back(id);
    }
    nearest->views.push_back({d, map_from_robot, time, sequence});
    nearest->centroid = d.centroid;
    nearest->last_time = time;
    update.assigned.push_back(nearest->id);
  }
  return update;
}

std::vector<Track> Tracker::EndAll() {
  std::vector<Track> ended;
  for (auto& [id, track] : live_) ended.push_back(std::move(track));
  live_.clear();
  return ended;
}

}  // namespace semap
