// The distance field of thesis Algorithm 1 and 3.4.2: distances to the nearest occupied
// cell, recomputed only around what changed, and always what a whole recomputation gives.

#include "core/mapping/distance_field.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "core/mapping/static_map.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"
#include "tests/support/scans.h"

namespace semap {
namespace {

TEST(DistanceField, MeasuresToTheNearestOccupiedCellAndRecomputesOnlyOnChange) {
  StaticMap map{StaticMap::Options{}};
  LaserScan scan = testing::OneBeam(2.0f);
  map.InsertScan({0.025, 0.025, 0.0}, scan);  // occupied: cell (40, 0), centre (2.025, 0.025)
  DistanceField field(DistanceField::Options{});
  EXPECT_TRUE(field.Update(map.grid()));
  EXPECT_NEAR(field.Distance({2.025, 0.025}), 0.0, 1e-6);
  EXPECT_NEAR(field.Distance({1.025, 0.025}), 1.0, 0.01);
  EXPECT_NEAR(field.Distance({2.025, 1.025}), 1.0, 0.01);
  EXPECT_NEAR(field.Distance({50.0, 50.0}), 3.0, 1e-9);  // saturates far away
  map.InsertScan({0.025, 0.025, 0.0}, scan);             // nothing changes state
  EXPECT_FALSE(field.Update(map.grid()));
  scan.ranges = {3.0f};
  for (int i = 0; i < 3; ++i) map.InsertScan({0.025, 0.025, 0.0}, scan);  // a new occupied cell
  EXPECT_TRUE(field.Update(map.grid()));
  EXPECT_EQ(field.computations(), 2u);
}

// The localiser's score reads the likelihood table in cell units (the pose scaled once);
// each point must read the very cell Likelihood(point) reads, outside included, and a
// point nowhere on the grid (NaN, huge, just below the first cell) must read `outside`.
TEST(DistanceField, ItsLikelihoodTableReadInCellUnitsIsTheSameAsByPoint) {
  StaticMap map{StaticMap::Options{}};
  map.InsertScan({0.025, 0.025, 0.0}, testing::OneBeam(2.0f));
  DistanceField::Options options;
  options.likelihood_sigma_m = 0.1;
  DistanceField field(options);
  field.Update(map.grid());
  const DistanceField::LikelihoodCells cells = field.likelihood_cells();
  ASSERT_GT(cells.width, 0);
  const double k = cells.cells_per_metre;
  auto by_cells = [&](const Eigen::Vector2d& p) { return cells.At(p.x() * k - cells.min.x, p.y() * k - cells.min.y); };
  std::mt19937 rng(7);
  // Beyond the field's own extent on every side, so that outside is sampled too; points
  // are drawn at cell centres plus up to 0.45 of a cell, away from the edges where the two
  // roundings of the same point may fall either side.
  std::uniform_int_distribution<int32_t> cell_x(cells.min.x - 20, cells.min.x + cells.width + 20);
  std::uniform_int_distribution<int32_t> cell_y(cells.min.y - 20, cells.min.y + cells.height + 20);
  std::uniform_real_distribution<double> within(-0.45, 0.45);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d p((cell_x(rng) + 0.5 + within(rng)) / k, (cell_y(rng) + 0.5 + within(rng)) / k);
    ASSERT_EQ(by_cells(p), field.Likelihood(p)) << p.transpose();
    inside += by_cells(p) != cells.outside;
  }
  EXPECT_GT(inside, 1000) << "points on the field itself";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector2d& nowhere : {Eigen::Vector2d(nan, 0.0), Eigen::Vector2d(0.0, nan), Eigen::Vector2d(1e300, 0.0),
                                         Eigen::Vector2d(-1e300, 0.0)}) {
    EXPECT_EQ(by_cells(nowhere), cells.outside);
  }
  EXPECT_EQ(cells.At(-0.5, 0.5), cells.outside) << "just below the first cell: truncation would give cell 0";
  EXPECT_EQ(cells.At(0.5, cells.height), cells.outside);
  // A field without a table has no cells to read.
  DistanceField plain(DistanceField::Options{});
  plain.Update(map.grid());
  EXPECT_EQ(plain.likelihood_cells().width, 0);
}

TEST(DistanceField, InterpolatesBetweenCellCentresWithItsGradient) {
  StaticMap map{StaticMap::Options{}};
  map.InsertScan({0.025, 0.025, 0.0}, testing::OneBeam(2.0f));  // occupied: cell (40, 0)
  DistanceField field(DistanceField::Options{});
  field.Update(map.grid());
  // On the cell centres it agrees with the plain field; between them it is smooth.
  EXPECT_NEAR(field.Interpolated({1.025, 0.025}, nullptr), field.Distance({1.025, 0.025}), 1e-6);
  const double step = 1e-4;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(1.51, 0.03), Eigen::Vector2d(2.013, 0.41), Eigen::Vector2d(2.5, -0.3)}) {
    Eigen::Vector2d gradient;
    const double d = field.Interpolated(p, &gradient);
    EXPECT_NEAR(d, (p - Eigen::Vector2d(2.025, 0.025)).norm(), 0.04) << p.transpose();
    const double dx = (field.Interpolated(p + Eigen::Vector2d(step, 0), nullptr) - d) / step;
    const double dy = (field.Interpolated(p + Eigen::Vector2d(0, step), nullptr) - d) / step;
    EXPECT_NEAR(gradient.x(), dx, 1e-3) << p.transpose();
    EXPECT_NEAR(gradient.y(), dy, 1e-3) << p.transpose();
  }
  Eigen::Vector2d outside;
  EXPECT_DOUBLE_EQ(field.Interpolated({80.0, 80.0}, &outside), 3.0);
  EXPECT_EQ(outside, Eigen::Vector2d::Zero());
}

// Over a map built scan by scan (the house's first day, then its second day localised
// at the true poses), the field kept up to date around the changes equals, cell for
// cell, a field computed afresh, distances and likelihoods; most updates were windows,
// not whole recomputations, and the localised day's (which only add occupied cells)
// lowered distances around the new cells more than ten times.
TEST(DistanceField, RecomputingAroundTheChangesGivesTheWholeComputation) {
  std::unique_ptr<sim::ScenarioRunner> runner = *sim::ScenarioRunner::Create(sim::HouseDays(3, 2));
  StaticMap map{StaticMap::Options{}};
  DistanceField::Options options;
  options.likelihood_sigma_m = 0.1;
  DistanceField kept{options};
  int frames = 0, compared = 0;
  uint64_t lowered_on_first_day = 0;
  while (std::optional<sim::SimFrame> f = runner->Next()) {
    if (f->truth.run == 0) {
      map.InsertScan(f->truth.robot_pose, *f->frame.scan);
    } else {
      map.InsertLocalisedScan(f->truth.robot_pose, *f->frame.scan);
    }
    kept.Update(map.grid());
    if (f->truth.run == 0) lowered_on_first_day = kept.lowering_computations();
    if (++frames % 40 != 0) continue;  // a fresh field is a whole computation: now and then
    DistanceField fresh{options};
    fresh.Update(map.grid());
    const CellBounds bounds = *map.grid().ObservedBounds();
    int differing = 0;
    for (int32_t y = bounds.min.y - 70; y <= bounds.max.y + 70; y += 1) {
      for (int32_t x = bounds.min.x - 70; x <= bounds.max.x + 70; x += 1) {
        const Eigen::Vector2d p = map.grid().CellCentre({x, y});
        differing += kept.Distance(p) != fresh.Distance(p) || kept.Likelihood(p) != fresh.Likelihood(p);
      }
    }
    EXPECT_EQ(differing, 0) << "frame " << frames;
    ++compared;
  }
  ASSERT_GE(compared, 20);
  EXPECT_GT(kept.window_computations(), kept.computations() / 3)
      << kept.window_computations() << " of " << kept.computations();
  const uint64_t lowered_on_second_day = kept.lowering_computations() - lowered_on_first_day;
  EXPECT_GT(lowered_on_second_day, 10u) << "the localised day's updates that only lowered distances";
}

// A batch of new occupied cells may come with one that stopped being occupied: the grid
// then gives no list of new cells (so a distance field recomputes its window instead).
TEST(DistanceField, TheGridListsNewlyOccupiedCellsOnlyWhenNothingElseChanged) {
  StaticMap map{StaticMap::Options{}};
  map.InsertScan({0.025, 0.025, 0.0}, testing::OneBeam(2.0f));  // cell (40, 0) occupied
  const uint64_t first = map.grid().occupied_version();
  EXPECT_FALSE(map.grid().OnlyNewlyOccupiedSince(first).has_value());  // nothing since
  map.InsertScan({0.025, 0.025, M_PI / 2}, testing::OneBeam(2.0f));    // (0, 40) occupied
  const std::optional<std::vector<CellIndex>> added = map.grid().OnlyNewlyOccupiedSince(first);
  ASSERT_TRUE(added.has_value());
  ASSERT_EQ(added->size(), 1u);
  EXPECT_EQ((*added)[0], (CellIndex{0, 40}));
  map.InsertScan({0.025, 0.025, 0.0}, testing::OneBeam(3.0f));  // (60, 0) occupied, (40, 0) crossed
  ASSERT_NE(map.grid().State({40, 0}), CellState::kOccupied);
  EXPECT_FALSE(map.grid().OnlyNewlyOccupiedSince(first).has_value()) << "(40, 0) stopped being occupied";
  EXPECT_TRUE(map.grid().OccupancyChangesSince(first).has_value());
}

// The grid knows where occupancy changed since a version, and says when it no longer does.
TEST(DistanceField, TheGridTellsWhereOccupancyChanged) {
  StaticMap map{StaticMap::Options{}};
  map.InsertScan({0.025, 0.025, 0.0}, testing::OneBeam(2.0f));  // cell (40, 0) occupied
  const uint64_t first = map.grid().occupied_version();
  EXPECT_FALSE(map.grid().OccupancyChangesSince(first).has_value());  // nothing since
  for (int i = 0; i < 3; ++i) map.InsertScan({0.025, 0.025, 0.0}, testing::OneBeam(3.0f));
  const std::optional<CellBounds> changed = map.grid().OccupancyChangesSince(first);
  ASSERT_TRUE(changed.has_value());
  // The new wall at 3 m, cell (60, 0), and the old one at 2 m, crossed three times since.
  EXPECT_EQ(changed->min.x, 40);
  EXPECT_EQ(changed->max.x, 60);
  EXPECT_EQ(changed->min.y, 0);
  EXPECT_EQ(changed->max.y, 0);
  // A restored tile is a change the grid does not itemise: readers recompute everything.
  map.mutable_grid().RestoreTile({0, 0}, *map.grid().FindTile({0, 0}));
  EXPECT_FALSE(map.grid().OccupancyChangesSince(first).has_value());
}

// ObservedBounds, kept as cells are first observed, is the rectangle of every observed cell.
TEST(DistanceField, ObservedBoundsFollowTheObservedCells) {
  std::unique_ptr<sim::ScenarioRunner> runner = *sim::ScenarioRunner::Create(sim::HouseDays(4, 1));
  StaticMap map{StaticMap::Options{}};
  int frames = 0;
  while (std::optional<sim::SimFrame> f = runner->Next()) {
    map.InsertScan(f->truth.robot_pose, *f->frame.scan);
    if (++frames % 100 != 0) continue;
    std::optional<CellBounds> counted;
    map.grid().ForEachStoredCell([&](const CellIndex& cell, float log_odds) {
      if (std::isnan(log_odds)) return;
      if (counted) {
        counted->Include({cell, cell});
      } else {
        counted = CellBounds{cell, cell};
      }
    });
    ASSERT_TRUE(counted && map.grid().ObservedBounds());
    EXPECT_EQ(map.grid().ObservedBounds()->min, counted->min);
    EXPECT_EQ(map.grid().ObservedBounds()->max, counted->max);
  }
  EXPECT_GT(frames, 100);
}

}  // namespace
}  // namespace semap
