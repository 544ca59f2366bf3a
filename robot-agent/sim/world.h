#ifndef SEMAP_ROBOT_AGENT_SIM_WORLD_H_
#define SEMAP_ROBOT_AGENT_SIM_WORLD_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/geometry/pose2.h"
#include "robot-agent/sim/catalogue.h"
#include "robot-agent/sim/segment_world.h"
#include "robot-agent/sim/shape.h"

namespace semap::sim {

// Ground-truth ids of what a beam or pixel hit.
inline constexpr int32_t kNoHit = -1;
inline constexpr int32_t kStaticStructure = 0;  // walls, floor, ceiling, furniture
// Movable object instances are numbered from 1.

// A movable object instance: a catalogue type at a pose.
struct Placed {
  int32_t id = 0;
  const ObjectType* type = nullptr;
  Pose2 pose;
  double elevation_m = 0.0;  // the height of the top it stands on; 0: the floor
};

// A spot on a piece of furniture's top where a small thing may stand.
struct SurfaceSpot {
  Pose2 pose;
  double elevation_m = 0.0;
};


// The simulated building: static walls and furniture, movable objects, and the places a
// scenario uses (dock, tour, placements, the person's path, the stage).
struct World {
  std::string name;
  double wall_height = 2.5;
  double wall_thickness = 0.1;
  SegmentWorld walls;                         // the faces of the wall slabs
  std::vector<SegmentWorld::Segment> wall_lines;  // the walls' centre lines, as written
  std::vector<Placed> furniture;  // ids are all kStaticStructure
  std::vector<Placed> objects;    // ids from 1
  std::vector<Pose2> placements;  // free spots (besides the objects' own)
  Pose2 dock;
  std::vector<Eigen::Vector2d> tour;
  std::vector<Eigen::Vector2d> person_path;
  Eigen::Vector2d stage = Eigen::Vector2d::Zero();

  // Adds an object and returns its id.
  int32_t AddObject(const ObjectType* type, const Pose2& pose);
};

// Spots on every top of the world's furniture, `spacing_m` apart and at least half that
// from the top's edges.
std::vector<SurfaceSpot> SurfaceSpots(const World& world, double spacing_m);

// Reads a world file (robot-agent/sim/world_file.proto, as JSON). `name_or_path` is a
// file path, or the name of a bundled world ("house", "lab"). Errors name the file and
// the problem (unknown type, malformed JSON, too few points).
absl::StatusOr<World> LoadWorld(const std::string& name_or_path);
// The same for a world file's text; `default_name` if the file gives none, `source` in errors.
absl::StatusOr<World> ParseWorld(const std::string& json, const std::string& default_name, const std::string& source);
std::string BundledWorldDirectory();

// One thing at one instant, ready for ray casting: its bands placed in the world.
struct SceneItem {
  int32_t id = kStaticStructure;
  Pose2 pose;
  std::vector<Band> bands;
  double reach = 0.0;
};

// Everything a sensor can see at time t: walls plus furniture, objects and the walking
// person (if any) where they are at t.
class Scene {
 public:
  Scene(const World& world, double time, const std::vector<SceneItem>& extra = {});

  struct LaserHit {
    double distance = 0.0;
    int32_t id = kNoHit;
    LaserSurface surface;
  };
  // The first thing a horizontal beam at height z meets, within max_range.
  std::optional<LaserHit> CastLaser(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                                    double z, double max_range) const;

  struct CameraHit {
    double distance = 0.0;
    int32_t id = kNoHit;
    Rgb colour;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  };
  // Which walls and items a sensor at `origin` could see within `range` and within
  // `half_angle` of the heading (a horizontal wedge): the rest need not be tested.
  struct Visible {
    std::vector<std::size_t> walls;
    std::vector<std::size_t> items;
  };
  Visible InWedge(const Eigen::Vector2d& origin, double heading, double half_angle, double range) const;

  // The first surface a 3D ray (unit direction) meets, floor and ceiling included, among
  // the `visible` walls and items.
  std::optional<CameraHit> CastCamera(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                      double max_range, const Visible& visible) const;

  const std::vector<SceneItem>& items() const { return items_; }

 private:
  const World& world_;
  std::vector<SceneItem> items_;
};

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_WORLD_H_
