// RGB-D segmentation (thesis 3.3.2) on simulated frames with known truth and on PCL's
// real Kinect and stereo clouds (../shared/data, SOURCES.md section B).

#include "core/rgbd/rgbd_segmenter.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/rgbd/coloured_cloud.h"
#include "core/perception/tracker.h"
#include "core/rgbd/pcd_file.h"
#include "core/rgbd/rgbd_views.h"
#include "robot-agent/sim/sensors.h"
#include "robot-agent/sim/world.h"

namespace semap {
namespace {

Eigen::Vector3f Centroid(const ColouredCloud& view) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (const ColouredPoint& p : view) sum += p.position;
  return sum / static_cast<float>(view.size());
}

// --- simulated frames --------------------------------------------------------------------

sim::World EmptyLab() {
  absl::StatusOr<sim::World> lab = sim::LoadWorld("lab");
  EXPECT_TRUE(lab.ok()) << lab.status();
  lab->furniture.clear();  // the 8 x 8 m walls
  return *lab;
}

struct SimulatedView {
  RgbdImage image;
  std::vector<int32_t> pixel_ids;
};

SimulatedView Look(const sim::World& world, const Pose2& robot, uint64_t seed) {
  const sim::Scene scene(world, 0.0);
  std::mt19937_64 rng(seed);
  SimulatedView out;
  out.image = sim::SimulateCamera(scene, robot, sim::CameraModel{}, 1.0, rng, &out.pixel_ids);
  return out;
}

RgbdSegmenter::Result SegmentInRobotFrame(const RgbdImage& image) {
  return RgbdSegmenter(RgbdSegmenter::Options{}).Segment(CloudFromImage(image, CloudOptions{}));
}

TEST(RgbdSegmenter, AnEmptyCornerGivesNoClusterOnTheFloorOrTheWalls) {
  const sim::World lab = EmptyLab();
  // Looking into the corner at (8, 8) from 2.5 m: floor and two walls in view.
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const SimulatedView view = Look(lab, Pose2{6.0, 6.0, std::numbers::pi / 4}, seed);
    const RgbdSegmenter::Result result = SegmentInRobotFrame(view.image);
    ASSERT_TRUE(result.floor.has_value());
    EXPECT_NEAR((*result.floor)[3], 0.0, 0.03);  // the floor is z = 0 of the robot frame
    EXPECT_GE(result.walls, 1);
    EXPECT_TRUE(result.views.empty());
  }
}

// Three things of different heights and colours 2 m ahead, apart from one another.
TEST(RgbdSegmenter, EachObjectInViewBecomesOneCluster) {
  sim::World lab = EmptyLab();
  const std::vector<std::pair<std::string, Eigen::Vector2d>> placed = {
      {"box_medium", {4.2, 3.3}}, {"chair_blue", {4.4, 4.1}}, {"bin_round", {4.1, 4.8}}};
  for (const auto& [type, at] : placed) lab.AddObject(*sim::FindType(type), {at.x(), at.y(), 0.3});
  const Pose2 robot{2.0, 4.0, 0.0};
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const RgbdSegmenter::Result result = SegmentInRobotFrame(Look(lab, robot, seed).image);
    ASSERT_EQ(result.views.size(), placed.size()) << "seed " << seed;
    std::vector<int> views_of(placed.size(), 0);
    for (const ColouredCloud& v : result.views) {
      const Eigen::Vector3f c = Centroid(v);
      const Eigen::Vector2d in_map = robot * Eigen::Vector2d(c.x(), c.y());
      for (std::size_t i = 0; i < placed.size(); ++i) views_of[i] += (in_map - placed[i].second).norm() < 0.3;
    }
    for (std::size_t i = 0; i < placed.size(); ++i) EXPECT_EQ(views_of[i], 1) << placed[i].first << ", seed " << seed;
  }
}

// A table 2.5 m ahead with a red mug, a green bottle and a book on it, a chair on the
// floor beside it; the camera 1.2 m up, tilted 25 degrees down (a table top seen from a
// camera at 0.9 m is a few rows of pixels). The segmenter finds the table top as a
// surface at its height, and each thing on it as a view standing on it.
TEST(RgbdSegmenter, ThingsOnATableStandOnItAndAChairStandsOnTheFloor) {
  sim::World lab = EmptyLab();
  lab.furniture.push_back({sim::kStaticStructure, *sim::FindType("table"), {4.5, 4.0, std::numbers::pi / 2}});
  const double top = (*sim::FindType("table"))->top_height_m;
  const std::vector<std::pair<std::string, Eigen::Vector2d>> on_table = {
      {"mug_red", {4.35, 3.7}}, {"bottle_green", {4.6, 4.25}}, {"book_yellow", {4.4, 4.45}}};
  for (const auto& [type, at] : on_table) {
    lab.objects.push_back({static_cast<int32_t>(lab.objects.size()) + 1, *sim::FindType(type), {at.x(), at.y(), 0.4}, top});
  }
  const Eigen::Vector2d chair_at(4.6, 2.7);
  lab.AddObject(*sim::FindType("chair_blue"), {chair_at.x(), chair_at.y(), 0.0});
  sim::CameraModel camera;
  camera.mount_z_m = 1.2;
  camera.tilt_down_deg = 25.0;
  const Pose2 robot{2.0, 4.0, 0.0};
  const RgbdSegmenter segmenter(RobotFrameSegmenterOptions());
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    std::mt19937_64 rng(seed);
    const RgbdImage image = sim::SimulateCamera(sim::Scene(lab, 0.0), robot, camera, 1.0, rng, nullptr);
    const RgbdSegmenter::Result result = segmenter.Segment(CloudFromImage(image, CloudOptions{}));
    ASSERT_EQ(result.surfaces.size(), 1u) << "seed " << seed;
    EXPECT_NEAR(result.surfaces[0].height_m, top, 0.03) << "seed " << seed;
    std::vector<int> standing_on_table(on_table.size(), 0);
    int chair_on_floor = 0;
    for (const ColouredCloud& v : result.views) {
      const Eigen::Vector3f c = Centroid(v);
      const Eigen::Vector2d in_map = robot * Eigen::Vector2d(c.x(), c.y());
      const Standing standing = segmenter.StandingOf(result, v);
      for (std::size_t i = 0; i < on_table.size(); ++i) {
        if ((in_map - on_table[i].second).norm() > 0.15) continue;
        EXPECT_EQ(standing.support, Support::kSurface) << on_table[i].first << ", seed " << seed;
        EXPECT_NEAR(standing.support_height_m, top, 0.03) << on_table[i].first << ", seed " << seed;
        EXPECT_GT(standing.bottom_m, top) << on_table[i].first << ", seed " << seed;
        ++standing_on_table[i];
      }
      if ((in_map - chair_at).norm() < 0.3) {
        EXPECT_EQ(standing.support, Support::kFloor) << "seed " << seed;
        EXPECT_GT(standing.top_m, 0.8f) << "seed " << seed;  // its back, 0.88 m high
        ++chair_on_floor;
      }
    }
    for (std::size_t i = 0; i < on_table.size(); ++i) {
      EXPECT_EQ(standing_on_table[i], 1) << on_table[i].first << ", seed " << seed;
    }
    EXPECT_EQ(chair_on_floor, 1) << "seed " << seed;
  }
}

// --- real clouds (camera frame: x right, y down, z forward) -----------------------------

std::string DataFile(const std::string& name) { return std::string(SEMAP_DATA_DIR) + "/" + name; }

ColouredCloud Load(const std::string& name) {
  absl::StatusOr<ColouredCloud> cloud = LoadPcd(DataFile(name));
  EXPECT_TRUE(cloud.ok()) << cloud.status();
  return cloud.ok() ? *cloud : ColouredCloud{};
}

// PCD files carry no camera pose. These were taken by a camera looking forward and
// tilted down by 30 to 50 degrees: up is -y turned towards the camera by 40 degrees, and
// the floor's normal is looked for within 20 degrees of it.
Eigen::Vector3f CameraUp(double tilt_deg) {
  const double t = tilt_deg * std::numbers::pi / 180.0;
  return Eigen::Vector3f(0.0f, static_cast<float>(-std::cos(t)), static_cast<float>(-std::sin(t)));
}

RgbdSegmenter::Options RealOptions() {
  RgbdSegmenter::Options options;
  options.floor_max_tilt_deg = 20.0;
  return options;
}

Eigen::Vector3f Extent(const ColouredCloud& view) {
  Eigen::Vector3f low = view[0].position, high = view[0].position;
  for (const ColouredPoint& p : view) {
    low = low.cwiseMin(p.position);
    high = high.cwiseMax(p.position);
  }
  return high - low;
}

RgbdSegmenter::Result SegmentReal(const std::string& name) {
  return RgbdSegmenter(RealOptions()).Segment(Load(name), CameraUp(40.0));
}

// A stereo camera over a table: the table is the floor here (the largest horizontal
// plane); the wall behind it is larger but vertical. The mug is what stands on it.
TEST(RgbdSegmenterOnRealClouds, TheTablePlaneIsFoundAndTheMugIsOneCluster) {
  const RgbdSegmenter::Result result = SegmentReal("table_scene_mug_stereo_textured.pcd");
  ASSERT_TRUE(result.floor.has_value());
  EXPECT_GT(result.floor_points * std::pow(RealOptions().voxel_m, 2), 0.1);  // m^2 of table in view
  ASSERT_EQ(result.views.size(), 1u);
  const Eigen::Vector3f extent = Extent(result.views[0]);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GT(extent[axis], 0.06f) << axis;  // a mug: about 10 cm each way
    EXPECT_LT(extent[axis], 0.18f) << axis;
  }
}

// A Kinect over a carpet: the milk carton and two bottles stand 3 to 10 cm apart.
TEST(RgbdSegmenterOnRealClouds, TheFloorIsRemovedAndTheCartonAndBottlesAreSeparate) {
  const RgbdSegmenter::Result result = SegmentReal("milk_cartoon_all_small_clorox.pcd");
  ASSERT_TRUE(result.floor.has_value());
  EXPECT_GT(result.floor_points * std::pow(RealOptions().voxel_m, 2), 1.5);  // m^2: the carpet fills most of the image
  std::vector<Eigen::Vector3f> near;
  for (const ColouredCloud& v : result.views) {
    const Eigen::Vector3f c = Centroid(v);
    if (c.norm() > 1.0f) continue;  // the three stand within a metre; farther things are other things
    near.push_back(c);
    const Eigen::Vector3f extent = Extent(v);
    EXPECT_LT(extent.maxCoeff(), 0.3f) << "one view holds more than one of them";
  }
  ASSERT_EQ(near.size(), 3u);
  for (std::size_t i = 0; i < near.size(); ++i) {
    for (std::size_t j = i + 1; j < near.size(); ++j) EXPECT_GT((near[i] - near[j]).norm(), 0.1f);
  }
}

// Three frames a quarter of a second apart, the camera moving, through the service's
// tracker (each view on the floor plane of the camera frame: x across, z ahead): every
// view of the later frames joins a track the first frame started. (The laptop and the
// box beside it touch, and are one view.) The tracker's gap is 10 cm here: its default
// half metre, meant for a room's laser views, makes one track of things 20 cm apart on a
// floor, and these views move 2.4 cm at most from frame to frame.
TEST(RgbdSegmenterOnRealClouds, TheSameObjectsKeepTheirTracksAcrossThreeFrames) {
  Tracker::Options gated;
  gated.max_distance_m = 0.1;
  Tracker tracker(gated);
  std::set<uint64_t> first_tracks;
  uint64_t sequence = 0;
  for (const char* name : {"frame_20121214T142255.814212.pcd", "frame_20121214T142256.068683.pcd",
                           "frame_20121214T142256.332395.pcd"}) {
    std::vector<Detection> detections;
    for (const ColouredCloud& v : SegmentReal(name).views) {
      Detection d{DetectionSource::kRgbd, {}, Eigen::Vector2d::Zero()};
      for (const ColouredPoint& p : v) d.points.emplace_back(p.position.x(), p.position.z());
      for (const Eigen::Vector2d& p : d.points) d.centroid += p / static_cast<double>(d.points.size());
      detections.push_back(std::move(d));
    }
    ++sequence;
    const Tracker::Update update = tracker.Process(detections, Pose2{}, 0.25 * static_cast<double>(sequence), sequence);
    if (sequence == 1) {
      ASSERT_GE(update.started.size(), 2u);
      first_tracks.insert(update.started.begin(), update.started.end());
      continue;
    }
    EXPECT_TRUE(update.started.empty()) << name;
    EXPECT_TRUE(update.ended.empty()) << name;
    const std::set<uint64_t> assigned(update.assigned.begin(), update.assigned.end());
    EXPECT_EQ(assigned, first_tracks) << name;
  }
}

// A Kinect held level in a corridor, five people walking away from it 1.8 to 2.7 m off;
// the two in the middle touch at the shoulder, and are cut apart between their heads.
TEST(RgbdSegmenterOnRealClouds, FivePeopleGiveFivePersonClusters) {
  ColouredCloud near;
  for (const ColouredPoint& p : Load("five_people.pcd")) {
    if (p.position.norm() < CloudOptions{}.max_depth_m) near.push_back(p);
  }
  const RgbdSegmenter::Result result = RgbdSegmenter(RealOptions()).Segment(near, CameraUp(5.0));
  ASSERT_TRUE(result.floor.has_value());
  int people = 0;
  for (const ColouredCloud& v : result.views) {
    float top = 0.0f;
    for (const ColouredPoint& p : v) top = std::max(top, result.floor->head<3>().dot(p.position) + (*result.floor)[3]);
    const Eigen::Vector3f extent = Extent(v);
    const bool person = top > 1.4f && std::max(extent.x(), extent.z()) < 0.7f;  // tall, one body wide
    people += person;
  }
  EXPECT_EQ(people, 5);
}

}  // namespace
}  // namespace semap
