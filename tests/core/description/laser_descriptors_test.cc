// Laser view descriptors (thesis 4.3): the invariances they are built for, and that they
// tell the simulator catalogue's objects apart.

#include "core/description/laser_descriptors.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/description/polyline.h"
#include "core/geometry/pose2.h"
#include "eval/recognition_dataset.h"

namespace semap {
namespace {

// The visible outline of a 0.4 x 0.3 m box corner and a 0.2 m-radius half-circle, as a
// laser 1.5 m away would see them, `spacing` apart along the outline.
std::vector<Eigen::Vector2d> BoxCorner(double spacing) {
  std::vector<Eigen::Vector2d> points;
  for (double s = 0.0; s <= 0.4; s += spacing) points.emplace_back(s, 0.0);
  for (double s = spacing; s <= 0.3; s += spacing) points.emplace_back(0.4, s);
  return points;
}
std::vector<Eigen::Vector2d> HalfCircle(double spacing) {
  std::vector<Eigen::Vector2d> points;
  for (double a = 0.0; a <= std::numbers::pi; a += spacing / 0.2) points.emplace_back(0.2 * std::cos(a), -0.2 * std::sin(a));
  return points;
}
std::vector<Eigen::Vector2d> Moved(const std::vector<Eigen::Vector2d>& points, const Pose2& by) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& p : points) out.push_back(by * p);
  return out;
}

double Distance(const std::optional<Descriptor>& a, const std::optional<Descriptor>& b) {
  EXPECT_TRUE(a && b);
  return a && b ? DescriptorDistance(a->type, a->values, b->values) : 1e9;
}

TEST(LaserDescriptors, HistogramsSumToOneAndChiSquareLiesInZeroOne) {
  const auto tld = ComputeTld(BoxCorner(0.01)), ppld = ComputePpld(BoxCorner(0.01));
  ASSERT_TRUE(tld && ppld);
  EXPECT_EQ(tld->values.size(), 12u * 15u);
  EXPECT_EQ(ppld->values.size(), 6u * 11u);
  double sum_tld = 0, sum_ppld = 0;
  for (float v : tld->values) sum_tld += v;
  for (float v : ppld->values) sum_ppld += v;
  EXPECT_NEAR(sum_tld, 1.0, 1e-5);
  EXPECT_NEAR(sum_ppld, 1.0, 1e-5);
  EXPECT_DOUBLE_EQ(SymmetricChiSquare(tld->values, tld->values), 0.0);
  const std::vector<float> a = {1, 0, 0}, b = {0, 0.5, 0.5};
  EXPECT_DOUBLE_EQ(SymmetricChiSquare(a, b), 1.0);  // disjoint histograms
}

TEST(LaserDescriptors, AreInvariantToRotationAndTranslation) {
  for (const auto& shape : {BoxCorner(0.01), HalfCircle(0.01)}) {
    for (const Pose2& move : {Pose2{3.0, -2.0, 1.0}, Pose2{-0.5, 4.0, -2.5}, Pose2{0.0, 0.0, std::numbers::pi / 2}}) {
      const auto moved = Moved(shape, move);
      EXPECT_LT(Distance(ComputeTld(shape), ComputeTld(moved)), 1e-4);
      // PPLD's reference angle is a 128-bin histogram peak, so a rotation moves relative
      // angles by up to half a bin (1.4 degrees) and a few pairs change bin.
      EXPECT_LT(Distance(ComputePpld(shape), ComputePpld(moved)), 0.03);
      EXPECT_NEAR(ComputeSize(shape)->values[0], ComputeSize(moved)->values[0], 1e-6);
    }
  }
}

TEST(LaserDescriptors, AreNearlyUnchangedWhenTheSameContourIsSampledSparser) {
  // 1 cm between returns (an object up close) against 4 cm (four times as far).
  for (const auto& make : {BoxCorner, HalfCircle}) {
    const auto dense = make(0.01), sparse = make(0.04);
    const double tld = Distance(ComputeTld(dense), ComputeTld(sparse));
    const double ppld = Distance(ComputePpld(dense), ComputePpld(sparse));
    std::cout << "dense against sparse sampling: TLD " << tld << ", PPLD " << ppld << "\n";
    EXPECT_LT(tld, 0.02);
    EXPECT_LT(ppld, 0.02);
  }
  // ...while two different shapes are far apart.
  EXPECT_GT(Distance(ComputeTld(BoxCorner(0.01)), ComputeTld(HalfCircle(0.01))), 0.1);
  EXPECT_GT(Distance(ComputePpld(BoxCorner(0.01)), ComputePpld(HalfCircle(0.01))), 0.1);
}

TEST(LaserDescriptors, SizeIsTheLongestDistanceBetweenTwoPoints) {
  EXPECT_NEAR(ComputeSize(BoxCorner(0.01))->values[0], 0.5, 0.01);  // the box's diagonal
  EXPECT_NEAR(ComputeSize(HalfCircle(0.01))->values[0], 0.4, 0.01);
  EXPECT_FALSE(ComputeSize({{0, 0}}).has_value());
  EXPECT_FALSE(ComputeTld({{0, 0}, {0.01, 0}}).has_value());  // shorter than the smoothing window
}

// Over the whole catalogue, seen along spirals: the TLD of an object from other viewpoints
// is closer than the TLDs of the other objects.
TEST(LaserDescriptors, TldOfOneObjectFromOtherViewpointsIsCloserThanOtherObjects) {
  eval::DatasetOptions options;
  options.kind = sim::ScenarioKind::kSpiral;
  options.runs_per_object = 1;
  options.laser_rate_hz = 2.0;
  absl::StatusOr<std::vector<eval::RecordedRun>> runs = eval::RecordRuns(options);
  ASSERT_TRUE(runs.ok()) << runs.status();
  std::vector<std::vector<Descriptor>> by_object;
  std::vector<std::string> names;
  for (const eval::RecordedRun& run : *runs) {
    std::vector<Descriptor> views;
    for (const eval::LaserView& v : run.views) {
      if (auto d = ComputeTld(v.points)) views.push_back(std::move(*d));
    }
    if (views.size() < 10) continue;  // seen too little to judge
    by_object.push_back(std::move(views));
    names.push_back(run.subject);
  }
  ASSERT_GE(by_object.size(), 15u) << "most of the catalogue should be seen by the laser";
  std::mt19937_64 rng(3);
  auto pick = [&](const std::vector<Descriptor>& v) -> const Descriptor& {
    return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
  };
  int closer = 0;
  for (std::size_t o = 0; o < by_object.size(); ++o) {
    double same = 0, other = 0;
    constexpr int kPairs = 200;
    for (int k = 0; k < kPairs; ++k) {
      same += SymmetricChiSquare(pick(by_object[o]).values, pick(by_object[o]).values);
      std::size_t q = std::uniform_int_distribution<std::size_t>(0, by_object.size() - 2)(rng);
      if (q >= o) ++q;
      other += SymmetricChiSquare(pick(by_object[o]).values, pick(by_object[q]).values);
    }
    closer += same < other;
    std::cout << names[o] << ": mean TLD distance " << same / kPairs << " to itself, " << other / kPairs
              << " to other objects\n";
  }
  std::cout << closer << " of " << by_object.size() << " objects closer to themselves\n";
  EXPECT_GE(closer, 0.9 * by_object.size());
}

}  // namespace
}  // namespace semap

namespace semap {
namespace {

// The TLD as thesis 4.3.2 states it, one triangle at a time: its acos, its bin, and its
// count spread over the nine bins around it as it is counted. ComputeTld gets the same
// histogram by other means (edge cosines, each pair's length once, one spreading pass).
std::vector<float> TldTriangleByTriangle(const std::vector<Eigen::Vector2d>& points, const TldOptions& options) {
  const std::vector<Eigen::Vector2d> kept =
      EvenlySpaced(MovingAverage(ResampleAlong(points, options.upsample_m), options.smoothing_window), options.points);
  std::vector<double> grid(options.angle_bins * options.norm_bins, 0.0);
  for (std::size_t j = 1; j + 1 < kept.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      for (std::size_t k = j + 1; k < kept.size(); ++k) {
        const Eigen::Vector2d u = kept[i] - kept[j], v = kept[k] - kept[j];
        const double denominator = u.norm() * v.norm();
        const double cosine = denominator > 0.0 ? std::clamp(u.dot(v) / denominator, -1.0, 1.0) : 1.0;
        const int a = HistogramBin(std::acos(cosine), 0.0, std::numbers::pi, options.angle_bins);
        const int r = std::min(static_cast<int>((kept[k] - kept[i]).norm() / options.norm_bin_m), options.norm_bins - 1);
        for (int da = -1; da <= 1; ++da) {
          for (int dr = -1; dr <= 1; ++dr) {
            if (a + da < 0 || a + da >= options.angle_bins || r + dr < 0 || r + dr >= options.norm_bins) continue;
            grid[(r + dr) * options.angle_bins + a + da] += (da == 0 ? 2.0 : 1.0) * (dr == 0 ? 2.0 : 1.0);
          }
        }
      }
    }
  }
  std::vector<float> histogram(grid.begin(), grid.end());
  NormaliseToOne(histogram);
  return histogram;
}

TEST(LaserDescriptors, TldIsTheTriangleCountOfTheThesis) {
  eval::DatasetOptions options;
  options.kind = sim::ScenarioKind::kApproach;
  options.runs_per_object = 1;
  options.object_types = {"armchair_red", "box_medium", "bin_round", "chair_blue", "luggage", "table_small"};
  absl::StatusOr<std::vector<eval::RecordedRun>> runs = eval::RecordRuns(options);
  ASSERT_TRUE(runs.ok()) << runs.status();
  int compared = 0, identical = 0;
  double worst = 0.0;
  for (const eval::RecordedRun& run : *runs) {
    for (std::size_t v = 0; v < run.views.size(); v += 5) {
      const std::optional<Descriptor> fast = ComputeTld(run.views[v].points);
      if (!fast) continue;
      const std::vector<float> reference = TldTriangleByTriangle(run.views[v].points, TldOptions{});
      ++compared;
      identical += fast->values == reference;
      worst = std::max(worst, SymmetricChiSquare(fast->values, reference));
    }
  }
  std::cout << identical << " of " << compared << " views identical, worst distance " << worst << "\n";
  ASSERT_GE(compared, 50);
  // A cosine within a rounding error of a bin's edge may fall on the other side of it;
  // nothing else may differ.
  EXPECT_GE(identical, compared * 95 / 100) << identical << " of " << compared;
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
}  // namespace semap
