// Replaying a directory of PCD frames: the real Kinect clouds of ../shared/data made
// back into the camera's images, its mounting found from the floor, a laser scan made
// from the points, and files that cannot be frames refused with their name.

#include "robot-agent/replay/pcd_frames.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/rgbd/coloured_cloud.h"
#include "core/rgbd/rgbd_views.h"
#include "core/sensors/frame_validation.h"
#include "tests/support/temp_dir.h"

namespace semap::replay {
namespace {

using ::testing::HasSubstr;

const char* const kSequence[] = {"frame_20121214T142255.814212.pcd", "frame_20121214T142256.068683.pcd",
                                 "frame_20121214T142256.332395.pcd"};

std::string DataFile(const std::string& name) { return std::string(SEMAP_DATA_DIR) + "/" + name; }

// A directory holding links to these files of ../shared/data.
void LinkInto(const testing::TempDir& dir, std::initializer_list<std::string> names) {
  for (const std::string& name : names) std::filesystem::create_symlink(DataFile(name), dir.File(name));
}

OrganisedCloud LoadOrganised(const std::string& name) {
  absl::StatusOr<OrganisedCloud> cloud = LoadOrganisedPcd(DataFile(name));
  EXPECT_TRUE(cloud.ok()) << cloud.status();
  return cloud.ok() ? *cloud : OrganisedCloud{};
}

RgbdImage Image(const std::string& name) {
  absl::StatusOr<RgbdImage> image = ImageFromCloud(LoadOrganised(name), {});
  EXPECT_TRUE(image.ok()) << image.status();
  return image.ok() ? *image : RgbdImage{};
}

TEST(PcdFrames, ListsADirectorysPcdFilesInNameOrder) {
  testing::TempDir dir;
  LinkInto(dir, {kSequence[2], kSequence[0], kSequence[1]});
  std::ofstream(dir.File("notes.txt")) << "not a frame\n";
  absl::StatusOr<std::vector<std::string>> files = ListPcdFrames(dir.path(), {});
  ASSERT_TRUE(files.ok()) << files.status();
  ASSERT_EQ(files->size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ((*files)[i], dir.File(kSequence[i]));

  EXPECT_EQ(ListPcdFrames(dir.File("missing"), {}).status().code(), absl::StatusCode::kNotFound);
  PcdReplayOptions few;
  few.max_files = 2;
  EXPECT_THAT(ListPcdFrames(dir.path(), few).status().message(), HasSubstr("more than 2 entries"));
  testing::TempDir empty;
  EXPECT_THAT(ListPcdFrames(empty.path(), {}).status().message(), HasSubstr("holds no .pcd file"));
}

TEST(PcdFrames, ReadsTheTimeInPclsFrameNames) {
  // 2012-12-14 14:22:55.814212 UTC.
  const std::optional<double> t = TimeFromFrameName("/any/where/frame_20121214T142255.814212.pcd");
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 1355494975.814212, 1e-5);
  EXPECT_NEAR(*TimeFromFrameName(kSequence[1]) - *t, 0.254471, 1e-5);
  EXPECT_EQ(TimeFromFrameName("office1.pcd"), std::nullopt);
  EXPECT_EQ(TimeFromFrameName("frame_2012T1422.pcd"), std::nullopt);
}

// The image, back-projected through the fitted intrinsics, gives the file's points again.
TEST(PcdFrames, AKinectCloudBecomesTheImageItWasTakenFrom) {
  const OrganisedCloud cloud = LoadOrganised("milk_cartoon_all_small_clorox.pcd");
  const RgbdImage image = Image("milk_cartoon_all_small_clorox.pcd");
  ASSERT_EQ(image.width, 640u);
  ASSERT_EQ(image.height, 480u);
  EXPECT_NEAR(image.fx, 525.0, 15.0);  // a Kinect's focal length, in pixels
  EXPECT_NEAR(image.fy, image.fx, 1.0);
  EXPECT_NEAR(image.cx, 320.0, 10.0);
  EXPECT_NEAR(image.cy, 240.0, 10.0);
  std::size_t with_depth = 0;
  for (uint32_t v = 0; v < image.height; ++v) {
    for (uint32_t u = 0; u < image.width; ++u) with_depth += image.DepthMm(u, v) > 0;
  }
  EXPECT_EQ(with_depth, 241407u);  // SOURCES.md: the pixels with finite xyz
  CloudOptions every_pixel;
  every_pixel.row_pixels = image.width;
  every_pixel.max_depth_m = 20.0;
  every_pixel.min_depth_m = 0.0;
  const ColouredCloud again = CloudFromImage(image, every_pixel);
  ASSERT_EQ(again.size(), with_depth);
  std::size_t i = 0;
  for (const ColouredPoint& p : cloud.points) {
    if (!std::isfinite(p.position.z())) continue;
    const ColouredPoint& q = again[i++];
    ASSERT_LT((q.position - p.position).norm(), 0.003f) << i;  // millimetre depths, sub-pixel fit
    ASSERT_EQ(q.rgb, p.rgb);
  }
}

TEST(PcdFrames, RefusesCloudsNoPinholeCameraTook) {
  // Each point pushed up to 10 % sideways: tens of pixels off any pinhole camera.
  OrganisedCloud warped = LoadOrganised("milk_cartoon_all_small_clorox.pcd");
  uint32_t lcg = 1;
  for (ColouredPoint& p : warped.points) {
    lcg = lcg * 1664525u + 1013904223u;
    p.position.x() *= 0.9f + 0.2f * static_cast<float>(lcg >> 8) / static_cast<float>(1u << 24);
  }
  EXPECT_THAT(ImageFromCloud(warped, {}).status().message(), HasSubstr("from a pinhole camera's"));
  OrganisedCloud mirrored = LoadOrganised("milk_cartoon_all_small_clorox.pcd");
  for (ColouredPoint& p : mirrored.points) p.position.x() = -p.position.x();
  EXPECT_THAT(ImageFromCloud(mirrored, {}).status().message(), HasSubstr("do not fit a camera"));
  OrganisedCloud dark = mirrored;
  for (ColouredPoint& p : dark.points) p.position.setConstant(NAN);
  EXPECT_THAT(ImageFromCloud(dark, {}).status().message(), HasSubstr("0 of its 307200 pixels have depth"));
}

// The floor of the carpet scene, in the robot frame of the mounting found, lies at z = 0
// and the carton and bottles stand upright on it, under 40 cm tall.
TEST(PcdFrames, TheCamerasMountingComesFromTheFloorInView) {
  RgbdImage image = Image("milk_cartoon_all_small_clorox.pcd");
  absl::StatusOr<CameraPose> mount = MountFromFloor(image);
  ASSERT_TRUE(mount.ok()) << mount.status();
  EXPECT_GT(mount->z, 0.3);  // a camera held over a carpet
  EXPECT_LT(mount->z, 1.5);
  EXPECT_GT(TiltDegrees(*mount), 20.0);  // looking down at things on the floor
  EXPECT_LT(TiltDegrees(*mount), 60.0);
  image.camera_pose = *mount;
  std::size_t low = 0, floor_level = 0, above = 0;
  for (const ColouredPoint& p : CloudFromImage(image, {})) {
    ++low;
    if (std::abs(p.position.z()) < 0.03f) ++floor_level;
    if (p.position.z() > 0.4f) ++above;
    EXPECT_GT(p.position.z(), -0.1f);  // nothing below the floor
  }
  EXPECT_GT(floor_level, low * 6 / 10);  // the carpet fills most of the image
  EXPECT_LT(above, low / 100);
}

TEST(PcdFrames, AGivenMountingTurnsTheCamerasViewIntoTheRobots) {
  const CameraPose mount = MountAt(1.0, 30.0);
  EXPECT_NEAR(TiltDegrees(mount), 30.0, 1e-4);
  // A point 2 m along the optical axis: ahead of the robot, and 1 m lower than the camera.
  const Eigen::Vector3f p = CameraRotation(mount) * Eigen::Vector3f(0, 0, 2) + CameraPosition(mount);
  EXPECT_NEAR(p.x(), 2.0 * std::cos(M_PI / 6), 1e-5);
  EXPECT_NEAR(p.y(), 0.0, 1e-5);
  EXPECT_NEAR(p.z(), 0.0, 1e-5);
  // The image's right (+x) is the robot's right (-y).
  EXPECT_LT((CameraRotation(mount) * Eigen::Vector3f::UnitX()).y(), -0.99f);
}

// A depth image of a plane 2 m ahead of the camera, facing it, at a Kinect's 57 degrees.
RgbdImage PlaneAhead() {
  RgbdImage image;
  image.width = 160;
  image.height = 120;
  image.fx = image.fy = 131.25;
  image.cx = 79.5;
  image.cy = 59.5;
  constexpr uint16_t kMillimetres = 2000;
  image.rgb.assign(3 * 160 * 120, 90);
  image.depth_le16.assign(2 * 160 * 120, 0);
  for (std::size_t i = 0; i < 160 * 120; ++i) image.SetDepthMm(i, kMillimetres);
  return image;
}

// A level camera 0.5 m up, facing a wall 2 m ahead: every beam meets the wall where it
// stands. Looking straight down at a floor 2 m below, it reports nothing, not free space.
TEST(PcdFrames, TheScanMeetsWhatStandsInTheLasersBandAndNoMore) {
  RgbdImage image = PlaneAhead();
  image.camera_pose = MountAt(0.5, 0.0);
  const LaserScan scan = ScanFromImage(image, {});
  const double half_field = std::atan(79.5 / 131.25);
  EXPECT_NEAR(scan.angle_min, -half_field, 0.01);
  EXPECT_NEAR(scan.BeamAngle(scan.ranges.size() - 1), half_field, 0.01);
  EXPECT_TRUE(ValidateFrame({"s", "r", "x", 1, 0.0, {}, scan, image, std::nullopt}).ok());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    EXPECT_NEAR(scan.ranges[i] * std::cos(scan.BeamAngle(i)), 2.0, 0.05) << i;
  }
  image.camera_pose = MountAt(2.0, 89.0);
  const LaserScan down = ScanFromImage(image, {});
  EXPECT_TRUE(ValidateFrame({"s", "r", "x", 1, 0.0, {}, down, image, std::nullopt}).ok());
  for (float r : down.ranges) EXPECT_EQ(r, 0.0f);
}

// The three frames of PCL's grabber test, a quarter second apart: valid frames with their
// recorded times, and the same views in each (the laptop with the box beside it, and
// what else stands on the floor) within a few centimetres, as the server's camera worker
// would see them.
TEST(PcdFrames, TheGrabbersSequenceReplaysAsValidFramesWithTheSameViews) {
  testing::TempDir dir;
  LinkInto(dir, {kSequence[0], kSequence[1], kSequence[2]});
  PcdFrameReader reader(*ListPcdFrames(dir.path(), {}), {});
  const RgbdViewExtractor extractor({});
  std::vector<std::vector<Eigen::Vector2d>> centroids;
  std::vector<double> times;
  while (std::optional<absl::StatusOr<SensorFrame>> frame = reader.Next()) {
    ASSERT_TRUE(frame->ok()) << frame->status();
    SensorFrame f = **frame;
    f.site_id = "pcd";  // the agent's to set
    f.session_id = "grabber";
    EXPECT_TRUE(ValidateFrame(f).ok()) << ValidateFrame(f);
    EXPECT_EQ(f.sequence, times.size() + 1);
    times.push_back(f.timestamp);
    EXPECT_GT(std::count_if(f.scan->ranges.begin(), f.scan->ranges.end(), [&](float r) { return f.scan->IsReturn(r); }), 20);
    std::vector<Eigen::Vector2d> seen;
    for (const DescribedRgbdView& view : extractor.Extract(*f.rgbd)) {
      seen.push_back(view.centroid);
      EXPECT_EQ(view.descriptors.size(), 3u);  // surflet, TBGR, colour opponent
    }
    centroids.push_back(seen);
  }
  ASSERT_EQ(times.size(), 3u);
  EXPECT_NEAR(times[1] - times[0], 0.254471, 1e-4);
  EXPECT_NEAR(times[2] - times[1], 0.263712, 1e-4);
  ASSERT_TRUE(reader.mount().has_value());
  ASSERT_GE(centroids[0].size(), 2u);
  for (int i = 1; i < 3; ++i) {
    ASSERT_EQ(centroids[i].size(), centroids[0].size()) << i;
    for (const Eigen::Vector2d& c : centroids[i]) {
      double nearest = INFINITY;
      for (const Eigen::Vector2d& before : centroids[i - 1]) nearest = std::min(nearest, (c - before).norm());
      EXPECT_LT(nearest, 0.05) << i;
    }
  }
}

TEST(PcdFrames, AFileThatCannotBeAFrameIsNamed) {
  testing::TempDir dir;
  LinkInto(dir, {kSequence[0], "milk.pcd"});
  std::ofstream(dir.File("z_junk.pcd")) << "not a cloud\n";
  PcdFrameReader reader(*ListPcdFrames(dir.path(), {}), {});
  ASSERT_TRUE(reader.Next()->ok());  // frame_... sorts first
  const absl::Status unorganised = reader.Next()->status();
  EXPECT_EQ(unorganised.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(unorganised.message(), HasSubstr("milk.pcd: an unorganised cloud"));
  const absl::Status junk = reader.Next()->status();
  EXPECT_EQ(junk.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(junk.message(), HasSubstr("z_junk.pcd: ")) << junk;
  EXPECT_FALSE(reader.Next().has_value());
}

TEST(PcdFrames, AFrameWithNoFloorInViewNeedsTheMountingGiven) {
  EXPECT_EQ(MountFromFloor(PlaneAhead()).status().code(), absl::StatusCode::kNotFound);  // a wall, all of it
}

}  // namespace
}  // namespace semap::replay
