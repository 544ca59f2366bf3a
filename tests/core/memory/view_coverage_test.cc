// From which sides a thing was seen (core/memory/view_coverage.h): bearings from its
// middle to the robot, in twelve sectors of the map frame.

#include "core/memory/view_coverage.h"

#include <numbers>

#include <gtest/gtest.h>

namespace semap {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ViewCoverage, BearingsFallInTwelveSectorsCountedFromTheMapsXAxis) {
  EXPECT_EQ(SectorOf(0.01), 0);
  EXPECT_EQ(SectorOf(kPi / 2 + 0.01), 3);
  EXPECT_EQ(SectorOf(-0.01), 11) << "just below the x axis";
  EXPECT_EQ(SectorOf(2 * kPi), 0);
  EXPECT_EQ(SectorOf(-7 * kPi / 2 + 0.01), 3) << "any angle";
  EXPECT_NEAR(SectorMiddle(0), kPi / 12, 1e-12);
  EXPECT_EQ(SectorOf(SectorMiddle(7)), 7);
}

TEST(ViewCoverage, ARobotPassingAlongOneSideSeesThatSideOnly) {
  const Eigen::Vector2d thing(0, 0);
  std::vector<Eigen::Vector2d> pass;  // a corridor 1.5 m north of it, from x = -1 to 1
  for (double x = -1; x <= 1; x += 0.1) pass.emplace_back(x, 1.5);
  const ViewSectors seen = SectorsSeenFrom(thing, pass, 0.3);
  EXPECT_EQ(seen, 0b11110u) << "bearings of 56 to 124 degrees: sectors 1 to 4";
  EXPECT_EQ(SectorCount(seen), 4);
  EXPECT_NEAR(SeenShare(seen), 4.0 / 12, 1e-12);
}

TEST(ViewCoverage, ViewsFromOnTopOfTheThingSayNothingOfASide) {
  EXPECT_EQ(SectorsSeenFrom({0, 0}, {{0.1, 0.1}, {0.0, 0.0}}, 0.3), 0u);
  EXPECT_EQ(SectorsSeenFrom({0, 0}, {{1, 0.01}, {NAN, 0}}, 0.3), 1u) << "a pose that is not a number is skipped";
  EXPECT_EQ(SeenShare(kAllViewSectors), 1.0);
  EXPECT_EQ(SectorCount(~ViewSectors{0}), kViewSectors) << "bits beyond the sectors are not sides";
}

}  // namespace
}  // namespace semap
