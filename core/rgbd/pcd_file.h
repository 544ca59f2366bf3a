#ifndef SEMAP_CORE_RGBD_PCD_FILE_H_
#define SEMAP_CORE_RGBD_PCD_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/rgbd/coloured_cloud.h"

namespace semap {

// A PCD file (any of PCL's encodings) as coloured points in the file's own frame, points
// without a finite position left out. Files without colour give grey points.
// NOT_FOUND for a missing file, INVALID_ARGUMENT for one PCL cannot read, or one of more
// than `max_points` points (the bound is checked before the points are copied).
absl::StatusOr<ColouredCloud> LoadPcd(const std::string& path, std::size_t max_points = 4'000'000);

// An organised cloud: a depth camera's points on its pixel grid, in the camera's frame.
// Pixel (u, v) is points[v * width + u]; a pixel without depth has a NaN position.
struct OrganisedCloud {
  uint32_t width = 0;
  uint32_t height = 0;
  ColouredCloud points;
};

// A PCD file holding an organised cloud (HEIGHT above 1, as a Kinect or stereo camera
// writes). The same errors as LoadPcd, and INVALID_ARGUMENT for an unorganised cloud,
// which has lost the pixel grid a camera frame needs.
absl::StatusOr<OrganisedCloud> LoadOrganisedPcd(const std::string& path, std::size_t max_points = 4'000'000);

}  // namespace semap

#endif  // SEMAP_CORE_RGBD_PCD_FILE_H_
