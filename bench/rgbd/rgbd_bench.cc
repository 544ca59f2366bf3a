// RGB-D segmentation and description per frame, on a simulated frame of the house (a
// Kinect 0.9 m up, tilted 20 degrees down, objects and furniture in view). The goal
// (issue 14): a 640 x 480 frame segmented and described in 33 ms on one core.

#include <random>
#include <utility>

#include <benchmark/benchmark.h>

#include "core/rgbd/coloured_cloud.h"
#include "core/rgbd/rgbd_descriptors.h"
#include "core/rgbd/rgbd_segmenter.h"
#include "robot-agent/sim/sensors.h"
#include "robot-agent/sim/world.h"

namespace semap {
namespace {

// A frame of the house looking at a few movable objects (the first of its tour's stops
// that shows at least two views).
RgbdImage HouseFrame(uint32_t width, uint32_t height) {
  static const sim::World house = *sim::LoadWorld("house");
  sim::CameraModel camera;
  camera.width = width;
  camera.height = height;
  const sim::Scene scene(house, 0.0);
  std::mt19937_64 rng(1);
  std::vector<int32_t> ids;
  const RgbdSegmenter segmenter{RgbdSegmenter::Options{}};
  for (const sim::Placed& object : house.objects) {
    for (double bearing = 0.0; bearing < 6.28; bearing += 0.785) {
      const Eigen::Vector2d at = object.pose.translation() - 2.0 * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
      RgbdImage image = sim::SimulateCamera(scene, Pose2{at.x(), at.y(), bearing}, camera, 1.0, rng, &ids);
      if (segmenter.Segment(CloudFromImage(image, CloudOptions{})).views.size() >= 2) return image;
    }
  }
  return sim::SimulateCamera(scene, house.dock, camera, 1.0, rng, &ids);
}

void BM_RgbdSegmentation(benchmark::State& state) {
  const RgbdImage image = HouseFrame(static_cast<uint32_t>(state.range(0)), static_cast<uint32_t>(state.range(1)));
  const RgbdSegmenter segmenter{RgbdSegmenter::Options{}};
  std::size_t views = 0;
  for (auto _ : state) {
    const RgbdSegmenter::Result r = segmenter.Segment(CloudFromImage(image, CloudOptions{}));
    views = r.views.size();
    benchmark::DoNotOptimize(r.views.data());
  }
  state.counters["views"] = static_cast<double>(views);
}
BENCHMARK(BM_RgbdSegmentation)->Args({640, 480})->Args({320, 240})->Unit(benchmark::kMillisecond);

// The views of the frame, described by one descriptor type (state.range(2)).
void BM_RgbdDescription(benchmark::State& state) {
  const RgbdImage image = HouseFrame(static_cast<uint32_t>(state.range(0)), static_cast<uint32_t>(state.range(1)));
  const RgbdSegmenter::Result r = RgbdSegmenter(RgbdSegmenter::Options{}).Segment(CloudFromImage(image, CloudOptions{}));
  const Eigen::Vector3f camera = CameraPosition(image.camera_pose);
  const auto type = static_cast<DescriptorType>(state.range(2));
  std::size_t points = 0;
  for (const ColouredCloud& v : r.views) points += v.size();
  for (auto _ : state) {
    for (const ColouredCloud& v : r.views) {
      std::optional<Descriptor> d = type == DescriptorType::kSurflet ? Surflet(v, camera, SurfletOptions{})
                                    : type == DescriptorType::kTbgr  ? Tbgr(v, TbgrOptions{})
                                                                     : ColourOpponent(v, ColourOpponentOptions{});
      benchmark::DoNotOptimize(d);
    }
  }
  state.SetLabel(DescriptorTypeName(type));
  state.counters["views"] = static_cast<double>(r.views.size());
  state.counters["points"] = static_cast<double>(points);
}
void DescriptorArgs(benchmark::internal::Benchmark* b) {
  for (auto [width, height] : {std::pair{640, 480}, std::pair{320, 240}}) {
    for (DescriptorType type : {DescriptorType::kSurflet, DescriptorType::kTbgr, DescriptorType::kColour}) {
      b->Args({width, height, static_cast<int>(type)});
    }
  }
}
BENCHMARK(BM_RgbdDescription)->Apply(DescriptorArgs)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semap
