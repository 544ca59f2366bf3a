#include "core/rgbd/pcd_file.h"

#include <cmath>
#include <filesystem>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace semap {

absl::StatusOr<ColouredCloud> LoadPcd(const std::string& path, std::size_t max_points) {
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
  const bool has_colour = std::any_of(header_only.fields.begin(), header_only.fields.end(),
                                      [](const pcl::PCLPointField& f) { return f.name == "rgb" || f.name == "rgba"; });
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  if (reader.read(path, cloud) != 0) return absl::InvalidArgumentError(absl::StrCat(path, ": unreadable point data"));
  ColouredCloud out;
  out.reserve(cloud.size());
  for (const pcl::PointXYZRGB& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const std::array<uint8_t, 3> grey = {128, 128, 128};
    out.push_back({Eigen::Vector3f(p.x, p.y, p.z), has_colour ? std::array<uint8_t, 3>{p.r, p.g, p.b} : grey});
  }
  return out;
}

}  // namespace semap
