#ifndef SEMAP_CORE_GEOMETRY_MOTION_STEP_H_
#define SEMAP_CORE_GEOMETRY_MOTION_STEP_H_

#include <cmath>

#include "core/geometry/pose2.h"

namespace semap {

// Whether `to` lies at least `metres` from `from`, or is turned at least `radians` from
// it: a motion filter's test (work is done again only once the robot has moved enough).
inline bool MovedAtLeast(const Pose2& from, const Pose2& to, double metres, double radians) {
  const Pose2 step = from.Inverse() * to;
  return step.translation().norm() >= metres || std::abs(step.theta) >= radians;
}

}  // namespace semap

#endif  // SEMAP_CORE_GEOMETRY_MOTION_STEP_H_
