#ifndef SEMAP_CORE_RECOGNITION_VIEW_FILTER_H_
#define SEMAP_CORE_RECOGNITION_VIEW_FILTER_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/recognition/word.h"

namespace semap {

// Thesis 4.3.4: a view joins a model only if its words differ from the last view that
// joined, or the object has moved more than a distance relative to the robot since then.
// It limits how much the model depends on the robot's trajectory: standing still in
// front of an object does not fill the model with one view.
class ViewFilter {
 public:
  struct Options {
    double min_relative_move_m = 0.10;
  };
  explicit ViewFilter(const Options& options) : options_(options) {}

  // `object_in_robot`: where the view's centroid lies in the robot's frame.
  bool Accept(const std::vector<Word>& words, const Eigen::Vector2d& object_in_robot);

 private:
  Options options_;
  std::optional<std::vector<Word>> last_words_;
  Eigen::Vector2d last_position_ = Eigen::Vector2d::Zero();
};

}  // namespace semap

#endif  // SEMAP_CORE_RECOGNITION_VIEW_FILTER_H_
