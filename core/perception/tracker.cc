#include "core/perception/tracker.h"

#include <algorithm>
#include <cmath>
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

void TrackView::Keep() {
  kept_offsets.reserve(kept_offsets.size() + detection.points.size());
  for (const Eigen::Vector2d& p : detection.points) kept_offsets.push_back((p - detection.centroid).cast<float>());
  std::vector<Eigen::Vector2d>().swap(detection.points);
}

double Tracker::Gap(const Detection& a, const Eigen::Vector2d& shift, const Detection& b) {
  if (a.points.empty() || b.points.empty()) return (a.centroid + shift - b.centroid).norm();
  // Strided so that two 500-point views cost at most 40 x 40 distances.
  const std::size_t step_a = std::max<std::size_t>(1, a.points.size() / 40);
  const std::size_t step_b = std::max<std::size_t>(1, b.points.size() / 40);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.points.size(); i += step_a) {
    for (std::size_t j = 0; j < b.points.size(); j += step_b) {
      best = std::min(best, (a.points[i] + shift - b.points[j]).squaredNorm());
    }
  }
  return std::sqrt(best);
}

Tracker::Update Tracker::Process(const std::vector<Detection>& detections, const Pose2& map_from_robot,
                                 double time, uint64_t sequence) {
  Update update;
  for (auto it = live_.begin(); it != live_.end();) {
    if (IsOver(it->second, time, sequence)) {
      update.ended.push_back(std::move(it->second));
      it = live_.erase(it);
    } else {
      ++it;
    }
  }
  // Detections are compared with each track's view from before this frame, so the second
  // cluster of one object is compared with where the object was, not with its first
  // cluster of this frame.
  std::map<uint64_t, std::size_t> reference;  // track id -> index of its previous view
  for (const auto& [id, track] : live_) reference[id] = track.views.size() - 1;
  for (const Detection& d : detections) {
    Track* nearest = nullptr;
    double best = options_.max_distance_m;
    for (auto& [id, track] : live_) {
      auto ref = reference.find(id);
      const Detection& previous = ref == reference.end() ? track.views.back().detection : track.views[ref->second].detection;
      const double dt = ref == reference.end() ? 0.0 : time - track.views[ref->second].time;
      const double gap = Gap(previous, track.velocity * dt, d);
      if (gap <= best) {
        best = gap;
        nearest = &track;
      }
    }
    if (!nearest) {
      const uint64_t id = next_id_++;
      nearest = &live_[id];
      nearest->id = id;
      update.started.push_back(id);
    }
    if (!nearest->views.empty() && nearest->views.back().sequence == sequence) {
      // A second detection of the same thing in this frame: one view of all its points.
      Detection& view = nearest->views.back().detection;
      const double n0 = static_cast<double>(view.points.size()), n1 = static_cast<double>(d.points.size());
      view.centroid = (view.centroid * n0 + d.centroid * n1) / std::max(1.0, n0 + n1);
      view.points.insert(view.points.end(), d.points.begin(), d.points.end());
    } else {
      if (!nearest->views.empty() && time > nearest->last_time) {
        // Exponential smoothing: views of one object wobble by a few centimetres.
        const Eigen::Vector2d measured = (d.centroid - nearest->centroid) / (time - nearest->last_time);
        nearest->velocity = 0.8 * nearest->velocity + 0.2 * measured;
      }
      nearest->views.push_back({d, {}, map_from_robot, time, sequence});
      update.updated.push_back(nearest->id);
    }
    nearest->centroid = nearest->views.back().detection.centroid;
    nearest->last_time = time;
    update.assigned.push_back(nearest->id);
  }
  // Only now, once every detection has been compared with the views from before it.
  for (uint64_t id : update.updated) {
    std::vector<TrackView>& views = live_.at(id).views;
    if (views.size() >= 2) views[views.size() - 2].Keep();
  }
  return update;
}

uint64_t Tracker::Attach(const Detection& detection, double time) const {
  uint64_t nearest = 0;
  double best = options_.max_distance_m;
  for (const auto& [id, track] : live_) {
    const TrackView& latest = track.views.back();
    const double gap = Gap(latest.detection, track.velocity * (time - latest.time), detection);
    if (gap <= best) {
      best = gap;
      nearest = id;
    }
  }
  return nearest;
}

bool Tracker::IsOver(const Track& track, double time, uint64_t sequence) const {
  if (time - track.last_time > options_.timeout_s) return true;
  if (track.views.empty()) return false;
  return sequence - track.views.back().sequence > options_.timeout_frames || track.views.size() >= options_.max_views;
}

std::optional<uint64_t> Tracker::OldestLiveSequence() const {
  std::optional<uint64_t> oldest;
  for (const auto& [id, track] : live_) {
    if (track.views.empty()) continue;
    const uint64_t first = track.views.front().sequence;
    if (!oldest || first < *oldest) oldest = first;
  }
  return oldest;
}

std::vector<Track> Tracker::EndAll() {
  std::vector<Track> ended;
  for (auto& [id, track] : live_) ended.push_back(std::move(track));
  live_.clear();
  return ended;
}

}  // namespace semap
