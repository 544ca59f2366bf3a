// Where a tracked thing stands: the footprint of its views since it last moved, walls left
// out.

#include "core/perception/footprint.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/mapping/occupancy_grid.h"

namespace semap {
namespace {

// Points along a segment, every 2 cm.
std::vector<Eigen::Vector2d> Segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  std::vector<Eigen::Vector2d> points;
  const int n = static_cast<int>((b - a).norm() / 0.02);
  for (int i = 0; i <= n; ++i) points.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return points;
}

TrackView View(std::vector<Eigen::Vector2d> points) {
  TrackView view;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) sum += p;
  view.detection.centroid = sum / static_cast<double>(points.size());
  view.detection.points = std::move(points);
  return view;
}

// A wall along y = 1 from x = -3 to 3, scanned from the origin.
struct WallMap {
  WallMap() {
    LaserScan scan;
    scan.angle_min = 0.3f;
    scan.angle_increment = 0.005f;
    scan.range_min = 0.1f;
    scan.range_max = 30.0f;
    for (double a = scan.angle_min; a < std::numbers::pi - 0.3; a += scan.angle_increment) {
      scan.ranges.push_back(static_cast<float>(1.0 / std::sin(a)));
    }
    for (int i = 0; i < 5; ++i) grid.InsertScan(Pose2{}, scan);
    field.Update(grid);
  }
  OccupancyGrid grid{OccupancyGrid::Options{}};
  DistanceField field{DistanceField::Options{}};
};

// A 0.4 m box centred at (0.5, 0.2): its four faces.
const Eigen::Vector2d kCentre{0.5, 0.2};
std::vector<Eigen::Vector2d> Face(int side) {
  const Eigen::Vector2d c[4] = {kCentre + Eigen::Vector2d(-0.2, -0.2), kCentre + Eigen::Vector2d(0.2, -0.2),
                                kCentre + Eigen::Vector2d(0.2, 0.2), kCentre + Eigen::Vector2d(-0.2, 0.2)};
  return Segment(c[side], c[(side + 1) % 4]);
}

TEST(Footprint, ViewsFromAroundAThingFindItsMiddleWhereItsLastViewSeesOneFace) {
  const WallMap map;
  Track track;
  for (int side = 0; side < 4; ++side) {
    for (int repeat = 0; repeat < (side == 0 ? 10 : 1); ++repeat) track.views.push_back(View(Face(side)));
  }
  track.views.push_back(View(Face(0)));
  const Eigen::Vector2d last = track.views.back().detection.centroid;
  ASSERT_GT((last - kCentre).norm(), 0.15) << "one face is well off the middle";
  const Eigen::Vector2d at = Footprint(track, map.field, FootprintOptions{});
  EXPECT_LT((at - kCentre).norm(), 0.04) << at.transpose() << ": the face seen eleven times counts once per cell";
}

TEST(Footprint, LeavesOutTheWallNoveltyDetectionTookInWithTheThing) {
  const WallMap map;
  // A box against the wall: its front face, and 1.2 m of the wall behind it (inliers
  // Algorithm 1 adds within its radius).
  std::vector<Eigen::Vector2d> seen = Segment({0.3, 0.6}, {0.7, 0.6});
  for (const Eigen::Vector2d& p : Segment({-0.1, 1.0}, {1.1, 1.0})) seen.push_back(p);
  Track track;
  track.views.push_back(View(seen));
  const Eigen::Vector2d at = Footprint(track, map.field, FootprintOptions{});
  EXPECT_NEAR(at.y(), 0.6, 0.03) << "the wall at y = 1 pulls nothing";
  EXPECT_NEAR(at.x(), 0.5, 0.03);
}

TEST(Footprint, AThingThatMovedIsWhereItStoppedAndAllWallIsTheLastView) {
  const WallMap map;
  Track walking;
  for (int step = 0; step < 10; ++step) {
    walking.views.push_back(View(Segment({-2.0 + 0.3 * step, -1.0}, {-1.8 + 0.3 * step, -1.0})));
  }
  const Eigen::Vector2d stopped = walking.views.back().detection.centroid;
  EXPECT_LT((Footprint(walking, map.field, FootprintOptions{}) - stopped).norm(), 0.3 + 1e-9)
      << "only the views within still_radius_m of the last count";
  Track wall;
  wall.views.push_back(View(Segment({-0.5, 1.0}, {0.5, 1.0})));
  EXPECT_LT((Footprint(wall, map.field, FootprintOptions{}) - wall.views.back().detection.centroid).norm(), 1e-9);
}

}  // namespace
}  // namespace semap
