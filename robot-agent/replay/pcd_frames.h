#ifndef SEMAP_ROBOT_AGENT_REPLAY_PCD_FRAMES_H_
#define SEMAP_ROBOT_AGENT_REPLAY_PCD_FRAMES_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/rgbd/pcd_file.h"
#include "core/sensors/sensor_frame.h"

namespace semap::replay {

// Replaying a directory of real RGB-D frames saved as organised PCD files (PCL's grabber
// and recorders write one file per frame). A PCD file is a cloud, not the registered
// depth and colour image the service takes, and it carries no camera pose and no laser:
// each file becomes an image again through the camera's intrinsics (fitted to its
// points), the camera's mounting comes from the floor in view unless given, and the laser
// scan is made from the cloud's points at a laser's height, the way ROS's
// depthimage_to_laserscan gives a camera-only robot a scan.
struct PcdReplayOptions {
  // The camera on the robot (robot_from_camera, the camera's optical frame: x right, y
  // down, z ahead); unset: found in the first frame from its floor (MountFromFloor).
  std::optional<CameraPose> mount;
  // Seconds between frames whose names carry no time.
  double frame_interval_s = 0.5;
  // The files are sent this many times over, as by a robot standing still and watching:
  // one cloud is then a camera track of `repeat` views (the service learns tracks of 5
  // views or more). The repeats' names' times are past, so they take frame_interval_s.
  int repeat = 1;
  // False: frames carry no scan (a robot with only a depth camera) but the robot's pose,
  // the map's origin; on a site no laser has mapped, everything the camera segments off
  // the floor and walls is a thing.
  bool with_scan = true;
  // A directory of more files than this is refused before any is read.
  std::size_t max_files = 100'000;
  std::size_t max_points = 4'000'000;  // per file, as LoadPcd
  // A cloud whose points sit farther than this from the pixels of the fitted pinhole
  // camera was not taken by one (or was moved after): refused, not sent wrong.
  double max_reprojection_px = 1.0;
  // The made-up laser: points between these heights above the floor, nearest per beam;
  // beams the width of the camera's field, this far apart.
  double scan_min_height_m = 0.05;
  double scan_max_height_m = 1.0;
  double scan_increment_deg = 0.5;
  // Beams with nothing in the height band report this, "no return", which the static map
  // takes as free space (StaticMap's no_return_clear_range_m): the segmentation's range.
  double scan_range_max_m = 4.0;
  double scan_range_min_m = 0.05;
  // ... but only where the camera saw the floor along the beam to within this of
  // scan_range_max_m. A camera tilted down sees the floor to 2 m or less; past that it
  // has not seen whether anything stands there, so such a beam reports 0, an invalid
  // reading that says nothing.
  double scan_open_margin_m = 0.3;
};

// The PCD files of `directory`, by name (PCL's recorders name frames by time, so name
// order is time order). NOT_FOUND for a missing directory, INVALID_ARGUMENT for one with
// no PCD file or more than max_files entries.
absl::StatusOr<std::vector<std::string>> ListPcdFrames(const std::string& directory, const PcdReplayOptions& options);

// The time in a name like PCL's "frame_20121214T142255.814212.pcd" (UTC seconds since
// 1970), if it holds one.
std::optional<double> TimeFromFrameName(const std::string& path);

// The registered image a camera took the cloud with: depths (z, millimetres), colours,
// and the pinhole intrinsics fitted by least squares to the pixels' points.
// INVALID_ARGUMENT when too few pixels have depth, or the points do not fit a pinhole
// camera within max_reprojection_px. The camera pose is left as the identity.
absl::StatusOr<RgbdImage> ImageFromCloud(const OrganisedCloud& cloud, const PcdReplayOptions& options);

// The camera's mounting from the floor it sees: the largest plane below the camera within
// the segmenter's tilt of horizontal, for cameras tilted 0 to 70 degrees down. Its height
// is the camera's height; the robot faces where the camera looks, levelled.
// NOT_FOUND when no floor is in view.
absl::StatusOr<CameraPose> MountFromFloor(const RgbdImage& image);

// A camera `height_m` above the floor, looking ahead and `tilt_deg` down.
CameraPose MountAt(double height_m, double tilt_deg);

// How far a mounted camera looks down from level, in degrees.
double TiltDegrees(const CameraPose& mount);

// The scan a laser at the camera's place on the robot, level, would see of the image's
// points in the height band (robot frame: the floor at z = 0), over the bearings the
// image covers.
LaserScan ScanFromImage(const RgbdImage& image, const PcdReplayOptions& options);

// The frames of a PCD directory, one at a time (a file is read when its frame is asked
// for: 1.5 MB an image at 640 x 480).
class PcdFrameReader {
 public:
  PcdFrameReader(std::vector<std::string> files, const PcdReplayOptions& options);
  // The next frame (robot standing at the odometry origin: PCD files carry no pose), an
  // error naming the file that cannot be used, or nullopt after the last.
  std::optional<absl::StatusOr<SensorFrame>> Next();
  std::size_t size() const { return files_.size() * static_cast<std::size_t>(options_.repeat); }
  // The mounting in use: given, or found in the first frame.
  const std::optional<CameraPose>& mount() const { return options_.mount; }

 private:
  absl::StatusOr<SensorFrame> Read(const std::string& path);
  double FrameTime(const std::string& path);

  std::vector<std::string> files_;
  PcdReplayOptions options_;
  std::size_t next_ = 0;
  double last_time_ = -1.0;
};

}  // namespace semap::replay

#endif  // SEMAP_ROBOT_AGENT_REPLAY_PCD_FRAMES_H_
