#include "core/rgbd/pcd_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace semap {

namespace {

constexpr std::array<uint8_t, 3> kGrey = {128, 128, 128};

// The file's points, checked for size (from the header, before they are read) and fields.
struct ReadCloud {
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  bool has_colour = false;
};

absl::StatusOr<ReadCloud> ReadPcd(const std::string& path, std::size_t max_points) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // errors are ours to report
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header_only;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, type = 0;
  unsigned int offset = 0;
  if (reader.readHeader(path, header_only, origin, orientation, version, type, offset) != 0) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a PCD file PCL can read"));
  }
  const std::size_t points = static_cast<std::size_t>(header_only.width) * header_only.height;
  if (points > max_points) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", points, " points, more than the ", max_points, " allowed"));
  }
  auto has_field = [&](const char* name) {
    return std::any_of(header_only.fields.begin(), header_only.fields.end(),
                       [&](const pcl::PCLPointField& f) { return f.name == name; });
  };
  // PCL's reader crashes on a header that promises no points; refuse what it cannot use.
  if (points == 0 || !has_field("x") || !has_field("y") || !has_field("z")) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": a PCD file needs points with x, y and z fields"));
  }
  ReadCloud read;
  read.has_colour = has_field("rgb") || has_field("rgba");
  if (reader.read(path, read.cloud) != 0 || read.cloud.size() != points) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": unreadable point data"));
  }
  return read;
}

bool Finite(const pcl::PointXYZRGB& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

ColouredPoint ToPoint(const pcl::PointXYZRGB& p, bool has_colour) {
  return {Eigen::Vector3f(p.x, p.y, p.z), has_colour ? std::array<uint8_t, 3>{p.r, p.g, p.b} : kGrey};
}

}  // namespace

absl::StatusOr<ColouredCloud> LoadPcd(const std::string& path, std::size_t max_points) {
  absl::StatusOr<ReadCloud> read = ReadPcd(path, max_points);
  if (!read.ok()) return read.status();
  ColouredCloud out;
  out.reserve(read->cloud.size());
  for (const pcl::PointXYZRGB& p : read->cloud) {
    if (Finite(p)) out.push_back(ToPoint(p, read->has_colour));
  }
  return out;
}

absl::StatusOr<OrganisedCloud> LoadOrganisedPcd(const std::string& path, std::size_t max_points) {
  absl::StatusOr<ReadCloud> read = ReadPcd(path, max_points);
  if (!read.ok()) return read.status();
  if (read->cloud.height <= 1) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": an unorganised cloud (HEIGHT 1, ", read->cloud.width,
                                                   " points); a camera frame needs the camera's pixel grid"));
  }
  OrganisedCloud out;
  out.width = read->cloud.width;
  out.height = read->cloud.height;
  out.points.reserve(read->cloud.size());
  constexpr float kNoDepth = std::numeric_limits<float>::quiet_NaN();
  for (const pcl::PointXYZRGB& p : read->cloud) {
    out.points.push_back(Finite(p) ? ToPoint(p, read->has_colour)
                                   : ColouredPoint{Eigen::Vector3f::Constant(kNoDepth), kGrey});
  }
  return out;
}

}  // namespace semap
