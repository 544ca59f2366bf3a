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
  double Reach() const;  // bounding radius of every band, metres
};

// The bands of `type` at time t (seconds). Only the walking person changes: its two legs
// swing back and forth along its x axis, 1.8 steps per second.
std::vector<Band> ShapeAt(const ObjectType& type, double t);

// Every type the simulator knows (at least 20 movable ones, and static furniture).
const std::vector<ObjectType>& Catalogue();
// NOT_FOUND naming the type and listing the known ones.
absl::StatusOr<const ObjectType*> FindType(const std::string& name);
std::vector<std::string> MovableTypeNames();

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_CATALOGUE_H_
