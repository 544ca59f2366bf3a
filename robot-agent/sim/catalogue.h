#ifndef SEMAP_ROBOT_AGENT_SIM_CATALOGUE_H_
#define SEMAP_ROBOT_AGENT_SIM_CATALOGUE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "robot-agent/sim/shape.h"

namespace semap::sim {

// A kind of thing in the world, modelled on the thesis's objects (Figures 4.4 and 5.5,
// section 5.4.1): its 3D shape as bands, its colours and laser surfaces.
struct ObjectType {
  std::string name;
  std::vector<Band> bands;
  bool movable = true;   // false: furniture that is part of the static structure
  bool walking = false;  // the walking person: legs swing with time (see ShapeAt)
  // A small thing (a mug, a bottle, a book) that stands on tables and desks, above the
  // laser's plane: scenarios place it on surfaces only, never among the floor's things.
  bool small = false;
  // A top things can stand on (a table's, a desk's): its height and its size about the
  // type's origin, along x and y. 0 high: none.
  double top_height_m = 0.0;
  double top_length_m = 0.0, top_width_m = 0.0;
  double Reach() const;  // bounding radius of every band, metres
};

// The bands of `type` at time t (seconds). Only the walking person changes: its two legs
// swing back and forth along its x axis, 1.8 steps per second.
std::vector<Band> ShapeAt(const ObjectType& type, double t);

// Every type the simulator knows (at least 20 movable ones, and static furniture).
const std::vector<ObjectType>& Catalogue();
// NOT_FOUND naming the type and listing the known ones.
absl::StatusOr<const ObjectType*> FindType(const std::string& name);
// The movable types scenarios put on the floor (small things not among them).
std::vector<std::string> MovableTypeNames();
// The small things' types.
std::vector<std::string> SmallTypeNames();

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_CATALOGUE_H_
