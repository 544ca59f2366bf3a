#include "core/recognition/track_modeller.h"

namespace semap {

bool TrackModeller::AddView(uint64_t track_id, const std::vector<Word>& words, const Eigen::Vector2d& centroid_in_robot,
                            int sensor) {
  if (words.empty()) return false;
  Growing& track = tracks_[track_id];
  ViewFilter& filter = track.filters.try_emplace(sensor, options_.filter).first->second;
  if (!filter.Accept(words, centroid_in_robot)) return false;
  track.builder.AddFrame(sensor, words);
  ++track.views;
  return true;
}

std::optional<TrackModel> TrackModeller::Finish(uint64_t track_id) {
  auto it = tracks_.find(track_id);
  if (it == tracks_.end()) return std::nullopt;
  TrackModel model{track_id, it->second.builder.graph(), it->second.views};
  tracks_.erase(it);
  return model;
}

const GraphOfViews* TrackModeller::Graph(uint64_t track_id) const {
  auto it = tracks_.find(track_id);
  return it == tracks_.end() ? nullptr : &it->second.builder.graph();
}

}  // namespace semap
