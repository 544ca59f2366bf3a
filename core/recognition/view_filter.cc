#include "core/recognition/view_filter.h"

namespace semap {

bool ViewFilter::Accept(const std::vector<Word>& words, const Eigen::Vector2d& object_in_robot) {
  const bool differs = !last_words_ || *last_words_ != words;
  const bool moved = (object_in_robot - last_position_).norm() > options_.min_relative_move_m;
  if (!differs && !moved) return false;
  last_words_ = words;
  last_position_ = object_in_robot;
  return true;
}

}  // namespace semap
