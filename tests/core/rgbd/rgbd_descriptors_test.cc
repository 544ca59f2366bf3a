// The RGB-D view descriptors (thesis 3.3.2, 5.4.1) on simulated views with known truth
// and on a real Kinect view.

#include "core/rgbd/rgbd_descriptors.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/rgbd/pcd_file.h"
#include "core/rgbd/rgbd_segmenter.h"
#include "core/recognition/online_dictionary.h"
#include "core/recognition/rgbd_vocabulary.h"
#include "robot-agent/sim/sensors.h"
#include "robot-agent/sim/world.h"

namespace semap {
namespace {

// The largest view of one object of `type` 2 m ahead of the camera in the empty lab,
// under `illumination`, seen from a robot turned by `heading` about it.
ColouredCloud ViewOf(const std::string& type, double illumination, double bearing, uint64_t seed) {
  absl::StatusOr<sim::World> lab = sim::LoadWorld("lab");
  EXPECT_TRUE(lab.ok()) << lab.status();
  lab->furniture.clear();
  const Eigen::Vector2d at(4.0, 4.0);
  lab->AddObject(*sim::FindType(type), {at.x(), at.y(), 0.0});
  const Eigen::Vector2d robot = at - 2.0 * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  const sim::Scene scene(*lab, 0.0);
  std::mt19937_64 rng(seed);
  std::vector<int32_t> ids;
  const RgbdImage image =
      sim::SimulateCamera(scene, Pose2{robot.x(), robot.y(), bearing}, sim::CameraModel{}, illumination, rng, &ids);
  const RgbdSegmenter::Result r = RgbdSegmenter(RgbdSegmenter::Options{}).Segment(CloudFromImage(image, CloudOptions{}));
  EXPECT_FALSE(r.views.empty()) << type;
  return r.views.empty() ? ColouredCloud{} : r.views[0];
}

const Eigen::Vector3f kCamera(0.1f, 0.0f, 0.9f);  // sim::CameraModel's mount in the robot frame

double Distance(const std::optional<Descriptor>& a, const std::optional<Descriptor>& b) {
  EXPECT_TRUE(a && b);
  return a && b ? DescriptorDistance(a->type, a->values, b->values) : 1e9;
}

double Sum(const Descriptor& d) {
  double s = 0;
  for (float v : d.values) s += v;
  return s;
}

TEST(RgbdDescriptors, EachIsAHistogramOfTheDocumentedSize) {
  const ColouredCloud view = ViewOf("armchair_red", 1.0, 0.0, 1);
  const std::optional<Descriptor> surflet = Surflet(view, kCamera, SurfletOptions{});
  const std::optional<Descriptor> tbgr = Tbgr(view, TbgrOptions{});
  const std::optional<Descriptor> colour = ColourOpponent(view, ColourOpponentOptions{});
  ASSERT_TRUE(surflet && tbgr && colour);
  EXPECT_EQ(surflet->values.size(), 625u);
  EXPECT_EQ(tbgr->values.size(), 48u);
  EXPECT_EQ(colour->values.size(), 256u);
  for (const Descriptor* d : {&*surflet, &*tbgr, &*colour}) EXPECT_NEAR(Sum(*d), 1.0, 1e-4);
  EXPECT_FALSE(Surflet(ColouredCloud(5), kCamera, SurfletOptions{}).has_value());  // too few points
}

// The nearest view to the camera in one of PCL's real clouds (camera frame, tilted down
// about 40 degrees, as in rgbd_segmenter_test.cc).
ColouredCloud NearestRealView(const std::string& name) {
  absl::StatusOr<ColouredCloud> cloud = LoadPcd(std::string(SEMAP_DATA_DIR) + "/" + name);
  EXPECT_TRUE(cloud.ok()) << cloud.status();
  if (!cloud.ok()) return {};
  RgbdSegmenter::Options options;
  options.floor_max_tilt_deg = 20.0;
  const double tilt = 40.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3f up(0.0f, static_cast<float>(-std::cos(tilt)), static_cast<float>(-std::sin(tilt)));
  RgbdSegmenter::Result r = RgbdSegmenter(options).Segment(*cloud, up);
  EXPECT_FALSE(r.views.empty());
  std::sort(r.views.begin(), r.views.end(), [](const ColouredCloud& a, const ColouredCloud& b) {
    return a.front().position.norm() < b.front().position.norm();
  });
  return r.views.empty() ? ColouredCloud{} : r.views.front();
}

// TBGR normalises each channel: a global change of gain and offset leaves it as it was.
// On a real printed carton exactly (but for 8-bit rounding); on the simulator, whose
// light also changes the shading against a fixed colour noise, within the coarse TBGR
// threshold and nearer than any other object.
TEST(RgbdDescriptors, TbgrIsUnchangedUnderAGlobalBrightnessChange) {
  const ColouredCloud carton = NearestRealView("milk_cartoon_all_small_clorox.pcd");
  ColouredCloud darker = carton;
  for (ColouredPoint& p : darker) {
    for (uint8_t& c : p.rgb) c = static_cast<uint8_t>(std::lround(0.7 * c + 10.0));
  }
  EXPECT_LT(Distance(Tbgr(carton, TbgrOptions{}), Tbgr(darker, TbgrOptions{})), 0.02);

  const double coarse = DefaultDictionaryThreshold(DescriptorType::kTbgr, DictionaryPrecision::kCoarse);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const std::optional<Descriptor> bright = Tbgr(ViewOf("armchair_red", 1.0, 0.0, seed), TbgrOptions{});
    const double to_dark = Distance(bright, Tbgr(ViewOf("armchair_red", 0.7, 0.0, seed), TbgrOptions{}));
    EXPECT_LT(to_dark, coarse) << seed;
    for (const char* other : {"box_large", "chair_blue", "bin_round"}) {
      EXPECT_LT(to_dark, Distance(bright, Tbgr(ViewOf(other, 1.0, 0.0, seed), TbgrOptions{}))) << other << " " << seed;
    }
  }
}

// Colour opponent divides by intensity: the simulator's brightest and dimmest runs leave a
// plain cover's histogram within the dictionary's threshold (it was 2.0 apart, disjoint,
// before the division). A plant, green leaves over an orange pot, moves farther as its
// dark leaves near the camera's noise, but stays nearer itself than the black armchair.
TEST(RgbdDescriptors, ColourOpponentIsUnchangedUnderADimmerLight) {
  const double threshold = RgbdVocabulary::Options{}.colour_threshold;
  const ColourOpponentOptions o;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    for (const char* type : {"armchair_red", "chair_blue", "plant_pot"}) {
      const std::optional<Descriptor> bright = ColourOpponent(ViewOf(type, 1.2, 0.0, seed), o);
      const double to_dim = Distance(bright, ColourOpponent(ViewOf(type, 0.8, 0.0, seed), o));
      if (std::string(type) != "plant_pot") {
        EXPECT_LT(to_dim, threshold) << type << " " << seed;
      }
      EXPECT_LT(to_dim, 0.5 * Distance(bright, ColourOpponent(ViewOf("armchair_black", 1.2, 0.0, seed), o))) << type;
    }
  }
}

// Surflet-pair features are angles and distances between oriented points: turning the
// view and the camera together changes none of them.
TEST(RgbdDescriptors, SurfletIsUnchangedUnderARotationOfTheView) {
  const ColouredCloud view = ViewOf("chair_blue", 1.0, 0.0, 2);
  std::mt19937_64 rng(7);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Quaternionf q = Eigen::Quaternionf(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3f shift(n(rng), n(rng), n(rng));
    ColouredCloud turned = view;
    for (ColouredPoint& p : turned) p.position = q * p.position + shift;
    EXPECT_LT(Distance(Surflet(view, kCamera, SurfletOptions{}), Surflet(turned, q * kCamera + shift, SurfletOptions{})),
              0.01);
  }
}

// The thesis's hard pair: the black and the red armchair have one shape. Their colours
// tell them apart beyond the precise colour threshold; their shapes do not tell them
// apart as well as shape tells an armchair from a box.
TEST(RgbdDescriptors, ColourTellsTheBlackArmchairFromTheRedOne) {
  const double precise = DefaultDictionaryThreshold(DescriptorType::kColour, DictionaryPrecision::kPrecise);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const ColouredCloud red = ViewOf("armchair_red", 1.0, 0.0, seed), black = ViewOf("armchair_black", 1.0, 0.0, seed);
    const ColouredCloud red_again = ViewOf("armchair_red", 1.0, 0.1, seed + 10);
    const ColourOpponentOptions o;
    EXPECT_GT(Distance(ColourOpponent(red, o), ColourOpponent(black, o)), precise) << seed;
    EXPECT_LT(Distance(ColourOpponent(red, o), ColourOpponent(red_again, o)), precise) << seed;
    const ColouredCloud box = ViewOf("box_large", 1.0, 0.0, seed);
    const SurfletOptions s;
    EXPECT_LT(Distance(Surflet(red, kCamera, s), Surflet(black, kCamera, s)),
              Distance(Surflet(red, kCamera, s), Surflet(box, kCamera, s)))
        << seed;
  }
}

}  // namespace
}  // namespace semap
