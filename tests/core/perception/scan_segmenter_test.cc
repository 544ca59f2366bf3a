#include "core/perception/scan_segmenter.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "robot-agent/sim/sensors.h"

namespace semap {
namespace {

// A scan of the empty lab with objects in it, noise-free, from (2, 4) facing +x.
LaserScan ScanOf(const std::vector<std::pair<std::string, Pose2>>& objects, std::vector<int32_t>* ids) {
  sim::World lab = *sim::LoadWorld("lab");
  lab.furniture.clear();
  for (const auto& [type, pose] : objects) lab.AddObject(*sim::FindType(type), pose);
  sim::LaserModel laser;
  laser.noise_sigma_m = 0.0;
  std::mt19937_64 rng(1);
  return sim::SimulateLaser(sim::Scene(lab, 0.0), {2.0, 4.0, 0.0}, laser, rng, ids);
}

TEST(ScanSegmenter, FindsAPlainViewOfAnObjectAndNotTheWalls) {
  std::vector<int32_t> ids;
  const LaserScan scan = ScanOf({{"box_medium", {4.0, 4.0, 0.0}}}, &ids);
  const std::vector<ScanSegment> segments = ScanSegmenter(ScanSegmenter::Options{}).Segment(scan, {2.0, 4.0, 0.0});
  ASSERT_EQ(segments.size(), 1u);
  for (std::size_t i = segments[0].first_beam; i <= segments[0].last_beam; ++i) EXPECT_EQ(ids[i], 1);
  // The box's 0.3 m face, seen whole.
  EXPECT_NEAR((segments[0].points.front() - segments[0].points.back()).norm(), 0.30, 0.02);
}

TEST(ScanSegmenter, DropsAnObjectPartlyHiddenBehindAnother) {
  std::vector<int32_t> ids;
  // A bin right in front of the box's left half.
  const LaserScan scan = ScanOf({{"box_large", {4.5, 4.0, std::numbers::pi / 2}}, {"bin_round", {3.2, 4.1, 0.0}}}, &ids);
  const std::vector<ScanSegment> segments = ScanSegmenter(ScanSegmenter::Options{}).Segment(scan, {2.0, 4.0, 0.0});
  ASSERT_FALSE(segments.empty());
  for (const ScanSegment& s : segments) {
    EXPECT_EQ(ids[(s.first_beam + s.last_beam) / 2], 2) << "only the bin is a plain view";
  }
}

TEST(ScanSegmenter, DropsSplitsAtTheEdgesOfTheFieldOfViewAndSmallOnes) {
  LaserScan scan;
  scan.angle_min = -1.0f;
  scan.angle_increment = 0.01f;
  scan.range_min = 0.1f;
  scan.range_max = 30.0f;
  scan.ranges.assign(201, 5.0f);
  for (int i = 0; i < 20; ++i) scan.ranges[i] = 1.0f;       // touches the first beam
  for (int i = 100; i < 104; ++i) scan.ranges[i] = 1.0f;    // 4 beams: noise
  const std::vector<ScanSegment> segments = ScanSegmenter(ScanSegmenter::Options{}).Segment(scan, {});
  EXPECT_TRUE(segments.empty());
}

}  // namespace
}  // namespace semap
