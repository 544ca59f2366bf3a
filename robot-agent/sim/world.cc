#include "robot-agent/sim/world.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "absl/strings/str_cat.h"
#include "sim/world_file.pb.h"  // generated from robot-agent/sim/world_file.proto

namespace semap::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr Rgb kWallColour{215, 210, 200}, kFloorColour{140, 120, 95}, kCeilingColour{240, 240, 240};

Pose2 FromFile(const v1::Pose& p) { return {p.x(), p.y(), NormaliseAngle(p.yaw_deg() * kDegree)}; }
Eigen::Vector2d FromFile(const v1::Vec2& v) { return {v.x(), v.y()}; }

}  // namespace

int32_t World::AddObject(const ObjectType* type, const Pose2& pose) {
  int32_t id = 1;
  for (const Placed& o : objects) id = std::max(id, o.id + 1);
  objects.push_back({id, type, pose});
  return id;
}

std::string BundledWorldDirectory() { return SEMAP_WORLD_DIR; }

absl::StatusOr<World> LoadWorld(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.ends_with(".json"));
  const std::string path = is_path ? name_or_path : BundledWorldDirectory() + "/" + name_or_path + ".json";
  std::ifstream in(path);
  if (!in) {
    return absl::NotFoundError(absl::StrCat("world '", name_or_path, "': cannot read ", path,
                                            " (bundled worlds: house, lab, hall, corridor, office, thesis-room)"));
  }
  std::stringstream text;
  text << in.rdbuf();
  return ParseWorld(text.str(), name_or_path, path);
}

namespace {

// A wall piece is a slab: the outline of the segment grown by half the thickness on every
// side, so that pieces meeting at a corner overlap instead of leaving a gap.
void AddWallSlab(const Eigen::Vector2d& a, const Eigen::Vector2d& b, World& world) {
  const double half = world.wall_thickness / 2;
  const Eigen::Vector2d along = (b - a).normalized() * half, across(-along.y(), along.x());
  const Eigen::Vector2d p0 = a - along - across, p1 = b + along - across, p2 = b + along + across,
                        p3 = a - along + across;
  world.walls.AddSegment(p0, p1);
  world.walls.AddSegment(p1, p2);
  world.walls.AddSegment(p2, p3);
  world.walls.AddSegment(p3, p0);
  world.wall_lines.push_back({a, b});
}

absl::Status AddWalls(const v1::WorldFile& file, const std::string& source, World& world) {
  for (int i = 0; i < file.walls_size(); ++i) {
    const v1::Polyline& line = file.walls(i);
    if (line.points_size() < 2) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": walls[", i, "] has ", line.points_size(),
                                                     " points; a wall needs at least 2"));
    }
    for (int k = 0; k + 1 < line.points_size(); ++k) {
      AddWallSlab(FromFile(line.points(k)), FromFile(line.points(k + 1)), world);
    }
    if (line.closed()) AddWallSlab(FromFile(line.points(line.points_size() - 1)), FromFile(line.points(0)), world);
  }
  return absl::OkStatus();
}

// The catalogue type `field`[i] names, which must be movable or static as its list says.
absl::StatusOr<const ObjectType*> ListedType(const std::string& source, const std::string& field, int i,
                                             const std::string& name, bool movable) {
  absl::StatusOr<const ObjectType*> type = FindType(name);
  if (!type.ok()) return absl::InvalidArgumentError(absl::StrCat(source, ": ", field, "[", i, "]: ", type.status().message()));
  if ((*type)->movable != movable) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", field, "[", i, "]: '", name, "' is ",
                                                   movable ? "static furniture" : "a movable object",
                                                   "; it belongs in ", movable ? "furniture" : "objects"));
  }
  return type;
}

absl::Status AddFurnitureAndObjects(const v1::WorldFile& file, const std::string& source, World& world) {
  for (int i = 0; i < file.furniture_size(); ++i) {
    absl::StatusOr<const ObjectType*> type = ListedType(source, "furniture", i, file.furniture(i).type(), false);
    if (!type.ok()) return type.status();
    world.furniture.push_back({kStaticStructure, *type, FromFile(file.furniture(i).pose())});
  }
  for (int i = 0; i < file.objects_size(); ++i) {
    absl::StatusOr<const ObjectType*> type = ListedType(source, "objects", i, file.objects(i).type(), true);
    if (!type.ok()) return type.status();
    world.AddObject(*type, FromFile(file.objects(i).pose()));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<World> ParseWorld(const std::string& json, const std::string& default_name, const std::string& source) {
  v1::WorldFile file;
  if (auto parsed = google::protobuf::util::JsonStringToMessage(json, &file); !parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", parsed.ToString()));
  }
  World world;
  world.name = file.name().empty() ? default_name : file.name();
  world.wall_height = file.wall_height() > 0 ? file.wall_height() : 2.5;
  world.wall_thickness = file.wall_thickness() > 0 ? file.wall_thickness() : 0.1;
  if (absl::Status walls = AddWalls(file, source, world); !walls.ok()) return walls;
  if (absl::Status things = AddFurnitureAndObjects(file, source, world); !things.ok()) return things;
  for (const v1::Pose& p : file.placements()) world.placements.push_back(FromFile(p));
  world.dock = FromFile(file.dock());
  for (const v1::Vec2& p : file.tour()) world.tour.push_back(FromFile(p));
  for (const v1::Vec2& p : file.person_path()) world.person_path.push_back(FromFile(p));
  world.stage = FromFile(file.stage());
  return world;
}

std::vector<SurfaceSpot> SurfaceSpots(const World& world, double spacing_m) {
  std::vector<SurfaceSpot> spots;
  for (const Placed& f : world.furniture) {
    const ObjectType& type = *f.type;
    if (type.top_height_m <= 0.0) continue;
    const int along = std::max(1, static_cast<int>(std::floor(type.top_length_m / spacing_m)));
    const int across = std::max(1, static_cast<int>(std::floor(type.top_width_m / spacing_m)));
    for (int i = 0; i < along; ++i) {
      for (int j = 0; j < across; ++j) {
        const Eigen::Vector2d local((i + 0.5) * spacing_m - along * spacing_m / 2,
                                    (j + 0.5) * spacing_m - across * spacing_m / 2);
        const Eigen::Vector2d at = f.pose * local;
        spots.push_back({{at.x(), at.y(), f.pose.theta}, type.top_height_m});
      }
    }
  }
  return spots;
}

Scene::Scene(const World& world, double time, const std::vector<SceneItem>& extra) : world_(world) {
  for (const std::vector<Placed>* group : {&world.furniture, &world.objects}) {
    for (const Placed& p : *group) {
      std::vector<Band> bands = ShapeAt(*p.type, time);
      for (Band& band : bands) {  // standing on a top: raised with it
        band.z_min += p.elevation_m;
        band.z_max += p.elevation_m;
      }
      items_.push_back({p.id, p.pose, std::move(bands), p.type->Reach()});
    }
  }
  items_.insert(items_.end(), extra.begin(), extra.end());
}

std::optional<Scene::LaserHit> Scene::CastLaser(const Eigen::Vector2d& origin,
                                                const Eigen::Vector2d& direction, double z,
                                                double max_range) const {
  std::optional<LaserHit> best;
  if (std::optional<double> wall = world_.walls.CastRay(origin, direction, max_range)) {
    best = LaserHit{*wall, kStaticStructure, {}};
  }
  for (const SceneItem& item : items_) {
    // Skip items the beam passes farther from than their bounding radius.
    const Eigen::Vector2d to_centre = item.pose.translation() - origin;
    const double along = to_centre.dot(direction);
    const double limit = best ? best->distance : max_range;
    if (along < -item.reach || along - item.reach > limit) continue;
    if ((to_centre - along * direction).squaredNorm() > item.reach * item.reach) continue;
    // Into the item's frame.
    const Pose2 item_from_world = item.pose.Inverse();
    const Eigen::Vector2d o = item_from_world * origin;
    const double c = std::cos(item_from_world.theta), s = std::sin(item_from_world.theta);
    const Eigen::Vector2d d(c * direction.x() - s * direction.y(), s * direction.x() + c * direction.y());
    for (const Band& band : item.bands) {
      if (z < band.z_min || z > band.z_max) continue;
      for (const Part& part : band.parts) {
        const double current = best ? best->distance : max_range;
        if (std::optional<Hit2> hit = IntersectPart(part, o, d, current)) {
          best = LaserHit{hit->distance, item.id, band.surface};
        }
      }
    }
  }
  return best;
}

Scene::Visible Scene::InWedge(const Eigen::Vector2d& origin, double heading, double half_angle,
                              double range) const {
  Visible visible;
  const Eigen::Vector2d forward(std::cos(heading), std::sin(heading));
  // A point (grown by `radius`) is inside the wedge when its bearing is within
  // half_angle plus the angle the radius subtends.
  auto in_wedge = [&](const Eigen::Vector2d& p, double radius) {
    const Eigen::Vector2d d = p - origin;
    const double distance = d.norm();
    if (distance <= radius) return true;
    if (distance - radius > range) return false;
    const double bearing = std::acos(std::clamp(d.dot(forward) / distance, -1.0, 1.0));
    return bearing <= half_angle + std::asin(std::min(1.0, radius / distance));
  };
  const auto& walls = world_.walls.segments();
  for (std::size_t i = 0; i < walls.size(); ++i) {
    // A segment is kept if any point along it, sampled every 0.25 m, is in the wedge.
    const double length = (walls[i].b - walls[i].a).norm();
    const int samples = std::max(1, static_cast<int>(std::ceil(length / 0.25)));
    for (int k = 0; k <= samples; ++k) {
      if (in_wedge(walls[i].a + (walls[i].b - walls[i].a) * (static_cast<double>(k) / samples), 0.25)) {
        visible.walls.push_back(i);
        break;
      }
    }
  }
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (in_wedge(items_[i].pose.translation(), items_[i].reach)) visible.items.push_back(i);
  }
  return visible;
}

std::optional<Scene::CameraHit> Scene::CastCamera(const Eigen::Vector3d& origin,
                                                  const Eigen::Vector3d& direction,
                                                  double max_range, const Visible& visible) const {
  std::optional<CameraHit> best;
  auto limit = [&] { return best ? best->distance : max_range; };
  // Floor and ceiling.
  if (direction.z() < -1e-9) {
    const double t = -origin.z() / direction.z();
    if (t < limit()) best = CameraHit{t, kStaticStructure, kFloorColour, {0, 0, 1}};
  } else if (direction.z() > 1e-9) {
    const double t = (world_.wall_height - origin.z()) / direction.z();
    if (t < limit()) best = CameraHit{t, kStaticStructure, kCeilingColour, {0, 0, -1}};
  }
  // Walls: where the ray's ground track crosses a wall segment below the wall's top.
  const Eigen::Vector2d ground = direction.head<2>();
  const double ground_norm = ground.norm();
  for (std::size_t w : visible.walls) {
    const SegmentWorld::Segment& wall = world_.walls.segments()[w];
    std::optional<double> t = IntersectSegment(origin.head<2>(), ground, wall.a, wall.b);
    if (!t || *t >= limit()) continue;
    const double z = origin.z() + *t * direction.z();
    if (z < 0 || z > world_.wall_height) continue;
    const Eigen::Vector2d e = (wall.b - wall.a).normalized();
    Eigen::Vector3d normal(-e.y(), e.x(), 0);
    if (normal.head<2>().dot(ground) > 0) normal = -normal;
    best = CameraHit{*t, kStaticStructure, kWallColour, normal};
  }
  for (std::size_t index : visible.items) {
    const SceneItem& item = items_[index];
    // Cull by how close the ray's ground track passes to the item's centre.
    const Eigen::Vector2d w = item.pose.translation() - origin.head<2>();
    double closest = w.norm();
    if (ground_norm > 1e-9) {
      const Eigen::Vector2d u = ground / ground_norm;
      const double a = w.dot(u);
      if (a > 0) closest = (w - a * u).norm();
    }
    if (closest > item.reach) continue;
    const Pose2 item_from_world = item.pose.Inverse();
    const Eigen::Vector2d o2 = item_from_world * Eigen::Vector2d(origin.head<2>());
    const double c = std::cos(item_from_world.theta), s = std::sin(item_from_world.theta);
    const Eigen::Vector3d o(o2.x(), o2.y(), origin.z());
    const Eigen::Vector3d d(c * direction.x() - s * direction.y(), s * direction.x() + c * direction.y(),
                            direction.z());
    for (const Band& band : item.bands) {
      for (const Part& part : band.parts) {
        if (std::optional<Hit3> hit = IntersectPrism(part, band.z_min, band.z_max, o, d, limit())) {
          // The normal back into the world frame.
          const Eigen::Vector3d n(c * hit->normal.x() + s * hit->normal.y(),
                                  -s * hit->normal.x() + c * hit->normal.y(), hit->normal.z());
          best = CameraHit{hit->distance, item.id, hit->on_top ? band.top_colour : band.side_colour, n};
        }
      }
    }
  }
  return best;
}

}  // namespace semap::sim
