#include "core/rgbd/rgbd_segmenter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace semap {
namespace {

using Point = pcl::PointXYZRGB;
using Cloud = pcl::PointCloud<Point>;

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

Cloud::Ptr ToPcl(const ColouredCloud& cloud) {
  Cloud::Ptr out(new Cloud);
  out->reserve(cloud.size());
  for (const ColouredPoint& p : cloud) {
    Point q(p.rgb[0], p.rgb[1], p.rgb[2]);
    q.x = p.position.x();
    q.y = p.position.y();
    q.z = p.position.z();
    out->push_back(q);
  }
  return out;
}

ColouredCloud FromPcl(const Cloud& cloud, const pcl::Indices& indices) {
  ColouredCloud out;
  out.reserve(indices.size());
  for (int i : indices) {
    const Point& p = cloud[static_cast<std::size_t>(i)];
    out.push_back({Eigen::Vector3f(p.x, p.y, p.z), {p.r, p.g, p.b}});
  }
  return out;
}

Cloud::Ptr VoxelFilter(const Cloud::Ptr& cloud, double leaf) {
  Cloud::Ptr out(new Cloud);
  pcl::VoxelGrid<Point> grid;  // averages each voxel's points and colours
  grid.setInputCloud(cloud);
  const float l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  grid.filter(*out);
  return out;
}

struct Plane {
  Eigen::Vector4f coefficients;
  pcl::PointIndices::Ptr inliers;
};

// The largest plane whose normal is perpendicular (`model` SACMODEL_PERPENDICULAR_PLANE)
// or parallel (SACMODEL_PARALLEL_PLANE: a vertical plane) to `axis`, within `eps`.
std::optional<Plane> LargestPlane(const Cloud::Ptr& cloud, pcl::SacModel model, const Eigen::Vector3f& axis,
                                  double eps_rad, const RgbdSegmenter::Options& options) {
  if (cloud->size() < 3) return std::nullopt;
  pcl::SACSegmentation<Point> ransac;
  ransac.setOptimizeCoefficients(true);
  ransac.setModelType(model);
  ransac.setMethodType(pcl::SAC_RANSAC);
  ransac.setAxis(axis);
  ransac.setEpsAngle(eps_rad);
  ransac.setDistanceThreshold(options.plane_distance_m);
  ransac.setMaxIterations(options.plane_iterations);
  ransac.setInputCloud(cloud);
  Plane plane{Eigen::Vector4f::Zero(), pcl::PointIndices::Ptr(new pcl::PointIndices)};
  pcl::ModelCoefficients coefficients;
  ransac.segment(*plane.inliers, coefficients);
  if (plane.inliers->indices.empty() || coefficients.values.size() != 4) return std::nullopt;
  plane.coefficients = Eigen::Vector4f(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                                       coefficients.values[3]);
  return plane;
}

// Keeps the points farther than `clearance` from the plane: above it only, or on
// either side.
Cloud::Ptr AwayFromPlane(const Cloud::Ptr& cloud, const Eigen::Vector4f& plane, double clearance, bool above_only) {
  Cloud::Ptr out(new Cloud);
  out->reserve(cloud->size());
  for (const Point& p : *cloud) {
    const float distance = plane.head<3>().dot(p.getVector3fMap()) + plane[3];
    if (distance > clearance || (!above_only && distance < -clearance)) out->push_back(p);
  }
  return out;
}

// The points whose height above `ground` lies within [low, high].
Cloud::Ptr Between(const Cloud::Ptr& cloud, const Eigen::Vector4f& ground, double low, double high) {
  Cloud::Ptr out(new Cloud);
  for (const Point& p : *cloud) {
    const float height = ground.head<3>().dot(p.getVector3fMap()) + ground[3];
    if (height >= low && height <= high) out->push_back(p);
  }
  return out;
}

// The floor: the largest horizontal plane, looked for near the frame's level when the
// options say the floor lies there. Its normal points up.
std::optional<Plane> FindFloor(const Cloud::Ptr& cloud, const Eigen::Vector3f& up, const RgbdSegmenter::Options& options) {
  const double offset = options.floor_max_offset_m;
  const Eigen::Vector4f level(up.x(), up.y(), up.z(), 0.0f);
  std::optional<Plane> floor =
      LargestPlane(offset < 0 ? cloud : Between(cloud, level, -offset, offset), pcl::SACMODEL_PERPENDICULAR_PLANE, up,
                   options.floor_max_tilt_deg * kRadiansPerDegree, options);
  if (!floor || floor->inliers->indices.size() < options.Voxels(options.floor_min_area_m2)) return std::nullopt;
  if (floor->coefficients.head<3>().dot(up) < 0) floor->coefficients = -floor->coefficients;
  return floor;
}

// The plane's horizontal length: the longest run of its inliers along the horizontal
// direction that lies in it without a gap wider than `max_gap`. Faces of things that
// merely stand in a line (a box, a bin and a chair side by side) are no wall.
double HorizontalLength(const Cloud& cloud, const pcl::Indices& inliers, const Eigen::Vector3f& normal,
                        const Eigen::Vector3f& up, double max_gap) {
  const Eigen::Vector3f along = up.cross(normal).normalized();
  std::vector<float> s;
  s.reserve(inliers.size());
  for (int i : inliers) s.push_back(along.dot(cloud[static_cast<std::size_t>(i)].getVector3fMap()));
  std::sort(s.begin(), s.end());
  double longest = 0.0;
  std::size_t start = 0;
  for (std::size_t k = 1; k <= s.size(); ++k) {
    if (k == s.size() || s[k] - s[k - 1] > max_gap) {
      longest = std::max(longest, static_cast<double>(s[k - 1] - s[start]));
      start = k;
    }
  }
  return longest;
}

// A view's extent on the floor: its points along two horizontal axes.
struct Footprint {
  Eigen::Vector2f low, high;
  bool Holds(const Eigen::Vector2f& p, float margin) const {
    return (p.array() >= low.array() - margin).all() && (p.array() <= high.array() + margin).all();
  }
};

Footprint FootprintOf(const FloorAxes& axes, const ColouredCloud& view) {
  Footprint f{axes.On(view[0].position), axes.On(view[0].position)};
  for (const ColouredPoint& p : view) {
    f.low = f.low.cwiseMin(axes.On(p.position));
    f.high = f.high.cwiseMax(axes.On(p.position));
  }
  return f;
}

// The level heights are measured from (Result::ground).
void SetGround(const Cloud& cloud, const Eigen::Vector3f& up, const RgbdSegmenter::Options& options,
               RgbdSegmenter::Result& result) {
  if (result.floor) {
    result.ground = *result.floor;
    result.ground_is_floor = true;
  } else if (options.floor_max_offset_m >= 0) {
    result.ground << up, 0.0f;
    result.ground_is_floor = true;
  } else {
    float lowest = std::numeric_limits<float>::max();
    for (const Point& p : cloud) lowest = std::min(lowest, up.dot(p.getVector3fMap()));
    result.ground << up, -lowest;
  }
}

// Tables and the like: horizontal planes at a table's height, large enough, taken out
// within their extent (a chair's back beside a table keeps its points at that height).
Cloud::Ptr RemoveSurfaces(Cloud::Ptr cloud, const Eigen::Vector3f& up, const RgbdSegmenter::Options& options,
                          RgbdSegmenter::Result& result) {
  const FloorAxes axes(up);
  for (int k = 0; k < options.max_surfaces; ++k) {
    const Cloud::Ptr band = Between(cloud, result.ground, options.surface_min_height_m, options.surface_max_height_m);
    std::optional<Plane> plane = LargestPlane(band, pcl::SACMODEL_PERPENDICULAR_PLANE, up,
                                              options.floor_max_tilt_deg * kRadiansPerDegree, options);
    if (!plane || plane->inliers->indices.size() < options.Voxels(options.surface_min_area_m2)) break;
    if (plane->coefficients.head<3>().dot(up) < 0) plane->coefficients = -plane->coefficients;
    RgbdSegmenter::Surface surface;
    const Eigen::Vector3f first = (*band)[static_cast<std::size_t>(plane->inliers->indices[0])].getVector3fMap();
    surface.low = surface.high = axes.On(first);
    double height_sum = 0.0;
    for (int i : plane->inliers->indices) {
      const Eigen::Vector3f p = (*band)[static_cast<std::size_t>(i)].getVector3fMap();
      surface.low = surface.low.cwiseMin(axes.On(p));
      surface.high = surface.high.cwiseMax(axes.On(p));
      height_sum += result.ground.head<3>().dot(p) + result.ground[3];
    }
    surface.height_m = static_cast<float>(height_sum / static_cast<double>(plane->inliers->indices.size()));
    Cloud::Ptr kept(new Cloud);
    kept->reserve(cloud->size());
    const Footprint extent{surface.low, surface.high};
    for (const Point& p : *cloud) {
      const bool on = std::abs(plane->coefficients.head<3>().dot(p.getVector3fMap()) + plane->coefficients[3]) <=
                          options.surface_clearance_m &&
                      extent.Holds(axes.On(p.getVector3fMap()), 0.0f);
      if (!on) kept->push_back(p);
    }
    cloud = kept;
    result.surfaces.push_back(surface);
  }
  return cloud;
}

std::vector<pcl::PointIndices> EuclideanClusters(const Cloud::Ptr& cloud, double tolerance, std::size_t min_points,
                                                 std::size_t max_points) {
  pcl::search::KdTree<Point>::Ptr tree(new pcl::search::KdTree<Point>);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<Point> extraction;
  extraction.setClusterTolerance(tolerance);
  extraction.setMinClusterSize(static_cast<pcl::uindex_t>(min_points));
  extraction.setMaxClusterSize(static_cast<pcl::uindex_t>(max_points));
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  extraction.extract(clusters);  // largest first
  return clusters;
}

// The surface a cluster stands on, if any: its lowest point (height above the ground) at
// the surface's height, its footprint's middle over the surface.
const RgbdSegmenter::Surface* SurfaceUnder(float bottom, const Eigen::Vector2f& middle,
                                           const RgbdSegmenter::Result& result, const RgbdSegmenter::Options& options) {
  for (const RgbdSegmenter::Surface& surface : result.surfaces) {
    const Footprint extent{surface.low, surface.high};
    if (std::abs(bottom - surface.height_m) <= options.support_tolerance_m &&
        extent.Holds(middle, static_cast<float>(options.cluster_tolerance_m))) {
      return &surface;
    }
  }
  return nullptr;
}

// A cluster's lowest and highest heights above the ground.
std::pair<float, float> HeightRange(const ColouredCloud& part, const Eigen::Vector4f& ground) {
  float bottom = std::numeric_limits<float>::max(), top = std::numeric_limits<float>::lowest();
  for (const ColouredPoint& p : part) {
    const float height = ground.head<3>().dot(p.position) + ground[3];
    bottom = std::min(bottom, height);
    top = std::max(top, height);
  }
  return {bottom, top};
}

bool OnASurface(const ColouredCloud& part, const Eigen::Vector3f& up, const RgbdSegmenter::Result& result,
                const RgbdSegmenter::Options& options) {
  const Footprint f = FootprintOf(FloorAxes(up), part);
  return SurfaceUnder(HeightRange(part, result.ground).first, 0.5f * (f.low + f.high), result, options) != nullptr;
}

// The clusters as views, the small ones added to the view standing over them. A small
// cluster standing on a table is a view of its own: a lone chair leg is on the floor.
std::vector<ColouredCloud> Views(const Cloud::Ptr& cloud, const Eigen::Vector3f& up,
                                 const RgbdSegmenter::Result& result, const RgbdSegmenter::Options& options) {
  std::vector<ColouredCloud> views, parts;
  for (const pcl::PointIndices& c : EuclideanClusters(cloud, options.cluster_tolerance_m,
                                                       options.Voxels(options.min_part_area_m2),
                                                       options.Voxels(options.max_view_area_m2))) {
    ColouredCloud cluster = FromPcl(*cloud, c.indices);
    const bool view = c.indices.size() >= options.Voxels(options.min_view_area_m2) ||
                      (c.indices.size() >= options.Voxels(options.min_view_on_surface_area_m2) &&
                       OnASurface(cluster, up, result, options));
    (view ? views : parts).push_back(std::move(cluster));
  }
  const FloorAxes axes(up);
  std::vector<Footprint> footprints;
  for (const ColouredCloud& v : views) footprints.push_back(FootprintOf(axes, v));
  for (const ColouredCloud& part : parts) {
    const Footprint f = FootprintOf(axes, part);
    const Eigen::Vector2f centre = 0.5f * (f.low + f.high);
    for (std::size_t i = 0; i < views.size(); ++i) {
      if (!footprints[i].Holds(centre, static_cast<float>(options.cluster_tolerance_m))) continue;
      views[i].insert(views[i].end(), part.begin(), part.end());
      break;
    }
  }
  return views;
}

}  // namespace

RgbdSegmenter::RgbdSegmenter(const Options& options) : options_(options) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
}

RgbdSegmenter::Result RgbdSegmenter::Segment(const ColouredCloud& input, const Eigen::Vector3f& up_in) const {
  Result result;
  const Eigen::Vector3f up = up_in.normalized();
  Cloud::Ptr cloud = VoxelFilter(ToPcl(input), options_.voxel_m);

  if (std::optional<Plane> floor = FindFloor(cloud, up, options_)) {
    result.floor = floor->coefficients;
    result.floor_points = floor->inliers->indices.size();
    cloud = AwayFromPlane(cloud, floor->coefficients, options_.floor_clearance_m, /*above_only=*/true);
  }

  // A vertical plane is a wall (tilt: 90 degrees from up, so SACMODEL_PARALLEL_PLANE, a
  // plane parallel to the axis) when it is long; the first that is not ends the search.
  for (int w = 0; w < options_.max_walls; ++w) {
    std::optional<Plane> wall = LargestPlane(cloud, pcl::SACMODEL_PARALLEL_PLANE, up,
                                             options_.wall_max_tilt_deg * kRadiansPerDegree, options_);
    if (!wall || wall->inliers->indices.size() < options_.Voxels(options_.wall_min_area_m2) ||
        HorizontalLength(*cloud, wall->inliers->indices, wall->coefficients.head<3>(), up, options_.wall_max_gap_m) <
            options_.wall_min_length_m) {
      break;
    }
    ++result.walls;
    cloud = AwayFromPlane(cloud, wall->coefficients, options_.wall_clearance_m, /*above_only=*/false);
  }

  if (cloud->empty()) return result;
  SetGround(*cloud, up, options_, result);  // heights for the surfaces and the people split
  cloud = RemoveSurfaces(cloud, up, options_, result);
  if (cloud->empty()) return result;
  for (const ColouredCloud& view : Views(cloud, up, result, options_)) {
    for (ColouredCloud& part : SplitAtHeads(view, up, result.ground, options_.people)) {
      result.views.push_back(std::move(part));
    }
  }
  return result;
}

Standing RgbdSegmenter::StandingOf(const Result& result, const ColouredCloud& view,
                                   const Eigen::Vector3f& up_in) const {
  Standing standing;
  if (view.empty()) return standing;
  standing.known = true;
  std::tie(standing.bottom_m, standing.top_m) = HeightRange(view, result.ground);
  const Footprint footprint = FootprintOf(FloorAxes(up_in.normalized()), view);
  if (const Surface* surface = SurfaceUnder(standing.bottom_m, 0.5f * (footprint.low + footprint.high), result, options_)) {
    standing.support = Support::kSurface;
    standing.support_height_m = surface->height_m;
  } else if (result.ground_is_floor && standing.bottom_m <= options_.support_tolerance_m) {
    standing.support = Support::kFloor;
  }
  return standing;
}

}  // namespace semap
