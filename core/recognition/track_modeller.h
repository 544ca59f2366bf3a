#ifndef SEMAP_CORE_RECOGNITION_TRACK_MODELLER_H_
#define SEMAP_CORE_RECOGNITION_TRACK_MODELLER_H_

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/recognition/graph_of_views.h"
#include "core/recognition/view_filter.h"

namespace semap {

// What a track has become: its graph-of-views model (thesis 5.3).
struct TrackModel {
  uint64_t track_id = 0;
  GraphOfViews graph;
  int views = 0;  // that passed the view filter
};

// Grows the graph-of-views of each live track of one session: views that pass the filter
// of thesis 4.3.4 add their words. Each sensor's views are filtered against that sensor's
// last view, and linked to it (5.3): a camera view says nothing of whether the laser's
// next one repeats the laser's last.
class TrackModeller {
 public:
  struct Options {
    ViewFilter::Options filter;
  };
  static constexpr int kLaserSensor = 0;
  static constexpr int kRgbdSensor = 1;

  explicit TrackModeller(const Options& options) : options_(options) {}

  // A view of the track: its words and where its centroid lay in the robot's frame.
  // Returns whether it joined the model.
  bool AddView(uint64_t track_id, const std::vector<Word>& words, const Eigen::Vector2d& centroid_in_robot,
               int sensor = kLaserSensor);

  // The track's model, which the modeller then forgets; nothing for a track it never saw.
  std::optional<TrackModel> Finish(uint64_t track_id);
  const GraphOfViews* Graph(uint64_t track_id) const;

 private:
  struct Growing {
    std::map<int, ViewFilter> filters;  // by sensor
    GraphOfViewsBuilder builder;
    int views = 0;
  };
  Options options_;
  std::map<uint64_t, Growing> tracks_;
};

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_TRACK_MODELLER_H_
