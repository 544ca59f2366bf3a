// When a scan shows an object gone from its place (core/memory/absence.h): every beam
// aimed at the place went on past it.

#include "core/memory/absence.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace semap {
namespace {

// A 360-beam scan all round, every beam returning at `range` (a room's far walls).
LaserScan RoundScan(float range, float range_max = 8.0f) {
  LaserScan scan;
  scan.angle_min = -static_cast<float>(M_PI);
  scan.angle_increment = static_cast<float>(2.0 * M_PI / 360.0);
  scan.range_max = range_max;
  scan.range_min = 0.05f;
  scan.ranges.assign(360, range);
  return scan;
}

// Sets the beams aimed within `half_width` of a point `distance` ahead to `range`.
void PutThingAhead(LaserScan& scan, double distance, double half_width, float range) {
  const double half_angle = std::atan2(half_width, distance);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (std::abs(scan.BeamAngle(i)) <= half_angle) scan.ranges[i] = range;
  }
}

const Eigen::Vector2d kPlaceAhead(2.0, 0.0);

TEST(Absence, AScanWhoseBeamsGoPastThePlaceSeesThroughIt) {
  EXPECT_EQ(LookAtPlace(RoundScan(5.0f), Pose2(), kPlaceAhead, {}), PlaceLook::kSeenThrough);
}

TEST(Absence, AThingStillThereStopsTheBeamsAtItsNearFace) {
  LaserScan scan = RoundScan(5.0f);
  PutThingAhead(scan, 2.0, 0.3, 1.75f);  // an armchair's front, 25 cm before its centre
  EXPECT_EQ(LookAtPlace(scan, Pose2(), kPlaceAhead, {}), PlaceLook::kSomethingThere);
  LaserScan just_behind = RoundScan(5.0f);
  PutThingAhead(just_behind, 2.0, 0.3, 2.2f);  // a sighting centred a little in front
  EXPECT_EQ(LookAtPlace(just_behind, Pose2(), kPlaceAhead, {}), PlaceLook::kSomethingThere);
}

TEST(Absence, OneBeamReturningFromThePlaceSaysSomethingIsThere) {
  LaserScan scan = RoundScan(5.0f);
  PutThingAhead(scan, 2.0, 0.02, 1.9f);  // a thin leg, one beam
  EXPECT_EQ(LookAtPlace(scan, Pose2(), kPlaceAhead, {}), PlaceLook::kSomethingThere);
}

TEST(Absence, SomethingInFrontHidesThePlace) {
  LaserScan scan = RoundScan(5.0f);
  PutThingAhead(scan, 1.0, 0.3, 1.0f);
  EXPECT_EQ(LookAtPlace(scan, Pose2(), kPlaceAhead, {}), PlaceLook::kNotSeen);
}

TEST(Absence, BeamsWithNoReturnPassThePlaceIfTheLaserReachesBeyondIt) {
  EXPECT_EQ(LookAtPlace(RoundScan(8.0f), Pose2(), kPlaceAhead, {}), PlaceLook::kSeenThrough);
  EXPECT_EQ(LookAtPlace(RoundScan(std::numeric_limits<float>::infinity()), Pose2(), kPlaceAhead, {}), PlaceLook::kSeenThrough);
  // A laser of 2.2 m cannot tell a place at 2 m empty from a thing just behind its centre.
  EXPECT_EQ(LookAtPlace(RoundScan(2.2f, 2.2f), Pose2(), kPlaceAhead, {}), PlaceLook::kNotSeen);
}

TEST(Absence, UnreadableBeamsSayNothing) {
  LaserScan scan = RoundScan(5.0f);
  PutThingAhead(scan, 2.0, 0.05, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(LookAtPlace(scan, Pose2(), kPlaceAhead, {}), PlaceLook::kNotSeen);
}

TEST(Absence, APlaceOutsideTheFieldOfViewOrRangeIsNotLookedAt) {
  LaserScan front = RoundScan(5.0f);  // a 180-degree laser facing ahead
  front.angle_min = -static_cast<float>(M_PI / 2);
  front.ranges.resize(180);
  EXPECT_EQ(LookAtPlace(front, Pose2(), kPlaceAhead, {}), PlaceLook::kSeenThrough);
  EXPECT_EQ(LookAtPlace(front, Pose2(), Eigen::Vector2d(-2.0, 0.0), {}), PlaceLook::kNotSeen) << "behind the laser";
  EXPECT_EQ(LookAtPlace(RoundScan(8.0f), Pose2(), Eigen::Vector2d(4.5, 0.0), {}), PlaceLook::kNotSeen) << "beyond 4 m";
  EXPECT_EQ(LookAtPlace(RoundScan(8.0f), Pose2(), Eigen::Vector2d(0.1, 0.0), {}), PlaceLook::kNotSeen) << "under the robot";
}

TEST(Absence, ThePlaceIsLookedAtFromWhereTheRobotAndItsLaserAre) {
  // The robot at (3, 1) facing +y, its laser 20 cm ahead of its centre: the place
  // (3, 3.2) is 2 m straight ahead of the laser.
  LaserScan scan = RoundScan(5.0f);
  scan.sensor_pose = Pose2{0.2, 0.0, 0.0};
  PutThingAhead(scan, 2.0, 0.3, 1.8f);
  const Pose2 map_from_robot{3.0, 1.0, M_PI / 2};
  EXPECT_EQ(LookAtPlace(scan, map_from_robot, Eigen::Vector2d(3.0, 3.2), {}), PlaceLook::kSomethingThere);
  EXPECT_EQ(LookAtPlace(scan, map_from_robot, Eigen::Vector2d(1.0, 1.0), {}), PlaceLook::kSeenThrough) << "to the robot's left";
}

}  // namespace
}  // namespace semap
