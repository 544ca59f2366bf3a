#ifndef SEMAP_CORE_MEMORY_ABSENCE_H_
#define SEMAP_CORE_MEMORY_ABSENCE_H_

#include <Eigen/Core>

#include "core/geometry/pose2.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// When a laser scan shows that an object is no longer where it was last seen: the beams
// aimed at its place all went on past it. Objects are moved; knowing which ones have left
// their places narrows down what a thing that appeared elsewhere can be (ObjectMemory).
struct AbsenceOptions {
  // Farther than this, beams spread apart and a small thing can fall between them.
  double max_distance_m = 4.0;
  // Nearer than this, the place is under or beside the robot, not ahead of it.
  double min_distance_m = 0.3;
  // Every beam within this of the place's centre (at its distance) must pass it: a
  // sighting's centre can lie a little off the thing, never a whole half-width.
  double half_width_m = 0.3;
  // ... and go on at least this far beyond the centre: a thing that is still there stops
  // the beam at its near face, before its centre.
  double pass_margin_m = 0.3;
  // Scans in a row that must see through a place, with none between them returning from
  // it, before its object counts as gone. One scan can be misplaced, or look between the
  // legs of a chair or the thin posts of a small robot, which return only now and then.
  int scans_to_miss = 10;
};

// What one scan says of a place.
enum class PlaceLook {
  kNotSeen,      // out of view or range, hidden behind something, or unreadable beams
  kSomethingThere,  // a beam aimed at it returned from within it
  kSeenThrough,  // every beam aimed within half_width_m of it went past it (a return
                 // beyond, or no return within the laser's range)
};

PlaceLook LookAtPlace(const LaserScan& scan, const Pose2& map_from_robot, const Eigen::Vector2d& place,
                      const AbsenceOptions& options);

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_ABSENCE_H_
