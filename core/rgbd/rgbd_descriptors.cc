#include "core/rgbd/rgbd_descriptors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include <pcl/features/normal_3d.h>
#include <pcl/features/pfh_tools.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

namespace semap {
namespace {

// Normals estimated over the whole view, at `sample_points` of its points drawn at
// random: a normal costs a neighbourhood search, and the pairs need no more points.
pcl::PointCloud<pcl::PointNormal>::Ptr WithNormals(const ColouredCloud& view, const Eigen::Vector3f& viewpoint,
                                                   const SurfletOptions& options) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
  points->reserve(view.size());
  for (const ColouredPoint& p : view) points->push_back(pcl::PointXYZ(p.position.x(), p.position.y(), p.position.z()));
  pcl::IndicesPtr sample(new pcl::Indices(points->size()));
  std::iota(sample->begin(), sample->end(), 0);
  std::mt19937_64 rng(options.seed);
  std::shuffle(sample->begin(), sample->end(), rng);
  sample->resize(std::min(sample->size(), options.sample_points));
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(points);
  estimation.setIndices(sample);
  estimation.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  estimation.setRadiusSearch(options.normal_radius_m);
  estimation.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());  // normals face the camera
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  pcl::PointCloud<pcl::PointNormal>::Ptr out(new pcl::PointCloud<pcl::PointNormal>);
  for (std::size_t k = 0; k < sample->size(); ++k) {
    const std::size_t i = static_cast<std::size_t>((*sample)[k]);
    if (!std::isfinite(normals[k].normal_x)) continue;  // too few neighbours
    pcl::PointNormal p;
    p.getVector3fMap() = (*points)[i].getVector3fMap();
    p.getNormalVector3fMap() = normals[k].getNormalVector3fMap();
    out->push_back(p);
  }
  return out;
}

struct PairFeatures {
  std::array<float, 4> f;  // theta in [-pi, pi], two cosines in [-1, 1], distance
};

std::vector<PairFeatures> RandomPairs(const pcl::PointCloud<pcl::PointNormal>& cloud, const SurfletOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, cloud.size() - 1);
  std::vector<PairFeatures> pairs;
  pairs.reserve(static_cast<std::size_t>(options.pairs));
  for (int k = 0; k < options.pairs; ++k) {
    const std::size_t i = pick(rng), j = pick(rng);
    if (i == j) continue;
    PairFeatures p;
    if (pcl::computePairFeatures(cloud[i].getVector4fMap(), cloud[i].getNormalVector4fMap(), cloud[j].getVector4fMap(),
                                 cloud[j].getNormalVector4fMap(), p.f[0], p.f[1], p.f[2], p.f[3])) {
      pairs.push_back(p);
    }
  }
  return pairs;
}

}  // namespace

std::optional<Descriptor> Surflet(const ColouredCloud& view, const Eigen::Vector3f& viewpoint,
                                  const SurfletOptions& options) {
  if (view.size() < options.min_points || options.bins < 1) return std::nullopt;
  const pcl::PointCloud<pcl::PointNormal>::Ptr cloud = WithNormals(view, viewpoint, options);
  if (cloud->size() < options.min_points) return std::nullopt;
  const std::vector<PairFeatures> pairs = RandomPairs(*cloud, options);
  float longest = 0.0f;
  for (const PairFeatures& p : pairs) longest = std::max(longest, p.f[3]);
  if (pairs.empty() || longest <= 0.0f) return std::nullopt;
  const int n = options.bins;
  Descriptor d{DescriptorType::kSurflet, std::vector<float>(static_cast<std::size_t>(n * n * n * n), 0.0f)};
  for (const PairFeatures& p : pairs) {
    const int theta = HistogramBin(p.f[0], -std::numbers::pi, std::numbers::pi, n);
    const int alpha = HistogramBin(p.f[1], -1.0, 1.0, n), phi = HistogramBin(p.f[2], -1.0, 1.0, n);
    const int distance = HistogramBin(p.f[3], 0.0, longest, n);
    const int index = theta + n * (alpha + n * (phi + n * distance));
    d.values[static_cast<std::size_t>(index)] += 1.0f;
  }
  NormaliseToOne(d.values);
  return d;
}

std::optional<Descriptor> Tbgr(const ColouredCloud& view, const TbgrOptions& options) {
  if (view.size() < options.min_points || options.bins < 1) return std::nullopt;
  std::array<double, 3> mean{}, variance{};
  for (const ColouredPoint& p : view) {
    for (int c = 0; c < 3; ++c) mean[c] += p.rgb[c];
  }
  for (double& m : mean) m /= static_cast<double>(view.size());
  for (const ColouredPoint& p : view) {
    for (int c = 0; c < 3; ++c) variance[c] += (p.rgb[c] - mean[c]) * (p.rgb[c] - mean[c]);
  }
  std::array<double, 3> sigma{};
  for (int c = 0; c < 3; ++c) {
    sigma[c] = std::max(options.min_spread, std::sqrt(variance[c] / static_cast<double>(view.size())));
  }
  const int n = options.bins;
  Descriptor d{DescriptorType::kTbgr, std::vector<float>(static_cast<std::size_t>(3 * n), 0.0f)};
  // Stored blue, green, red, as the name says.
  for (const ColouredPoint& p : view) {
    for (int c = 0; c < 3; ++c) {
      const double z = (p.rgb[c] - mean[c]) / sigma[c];
      d.values[static_cast<std::size_t>((2 - c) * n + HistogramBin(z, -options.range, options.range, n))] += 1.0f;
    }
  }
  NormaliseToOne(d.values);
  return d;
}

std::optional<Descriptor> ColourOpponent(const ColouredCloud& view, const ColourOpponentOptions& options) {
  if (view.size() < options.min_points || options.bins < 1) return std::nullopt;
  const int n = options.bins;
  Descriptor d{DescriptorType::kColour, std::vector<float>(static_cast<std::size_t>(n * n), 0.0f)};
  for (const ColouredPoint& p : view) {
    const double r = p.rgb[0] / 255.0, g = p.rgb[1] / 255.0, b = p.rgb[2] / 255.0;
    const double intensity = std::max(r + g + b, options.min_intensity);
    const double o1 = (r - g) / intensity, o2 = (r + g - 2.0 * b) / intensity;
    d.values[static_cast<std::size_t>(HistogramBin(o1, -1.0, 1.0, n) + n * HistogramBin(o2, -2.0, 1.0, n))] += 1.0f;
  }
  NormaliseToOne(d.values);
  return d;
}

}  // namespace semap
