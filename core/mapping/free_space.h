#ifndef SEMAP_CORE_MAPPING_FREE_SPACE_H_
#define SEMAP_CORE_MAPPING_FREE_SPACE_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/mapping/occupancy_grid.h"

namespace semap {

// Where a robot may drive in the static map: cells the map knows as free, at least the
// robot's clearance from every cell it knows as occupied. Unknown cells are not driven
// through (nothing says they are free). Made once from the grid, over its observed cells;
// routes are shortest 8-connected paths over it (Dijkstra), cut to straight legs.
class FreeSpace {
 public:
  struct Options {
    // The robot's radius and a margin. Looks driven at 0.3 m from the house's walls and
    // furniture made a third more objects of nothing (close by, a table's legs return
    // where the tour's beams had seen free): 35 against 14 in two seeds of eight days; at
    // 0.45, 27 (docs/results.md, issue 27).
    double clearance_m = 0.45;
    // Cells planned over at most (a 100 m square at 5 cm, 6 bytes each for a search):
    // what a client's call makes the server allocate is bounded by this.
    std::size_t max_cells = 4'000'000;
  };

  // Where the routes may go: a square round a point (what a planner asks of a robot's
  // surroundings need not cost the whole building).
  struct Window {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double half_side_m = 0.0;
  };

  // Over the map's observed cells (within the window, when given). FAILED_PRECONDITION
  // when there are none, or more than max_cells.
  static absl::StatusOr<FreeSpace> Of(const OccupancyGrid& grid, const Options& options,
                                      const std::optional<Window>& window = std::nullopt);

  // Closes the cells within `radius_m` of `centre`: a thing the map does not hold as
  // structure (a movable object) that routes must keep away from.
  void Close(const Eigen::Vector2d& centre, double radius_m);

  bool Passable(const Eigen::Vector2d& point) const;
  // Every point of the segment is passable (checked at half-cell steps).
  bool Clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // The passable cell centre nearest to `point` within `radius_m`, if any: a robot
  // parked close to a wall stands inside the clearance.
  std::optional<Eigen::Vector2d> NearestPassable(const Eigen::Vector2d& point, double radius_m) const;

  // Shortest driving distances from one start to every passable cell.
  class Reach {
   public:
    bool Reaches(const Eigen::Vector2d& point) const;
    // Metres along the shortest path; infinity when unreachable.
    double DistanceTo(const Eigen::Vector2d& point) const;
    // The path from the start to `point` as straight legs (start and point included);
    // empty when unreachable.
    std::vector<Eigen::Vector2d> PathTo(const Eigen::Vector2d& point) const;

   private:
    friend class FreeSpace;
    const FreeSpace* space_ = nullptr;
    Eigen::Vector2d start_ = Eigen::Vector2d::Zero();
    std::vector<float> distance_;
    std::vector<int32_t> parent_;
  };
  // From a passable `start` (else nothing is reached). With `targets`, the search stops
  // once each target is reached or known unreachable: distances and paths are then the
  // shortest for the targets (and for what lies nearer than the farthest of them), and
  // other points may count as unreached. The Reach must not outlive this FreeSpace, nor
  // be used after Close.
  Reach From(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& targets = {}) const;

 private:
  FreeSpace(const OccupancyGrid& grid, CellBounds bounds, const Options& options);
  std::optional<std::size_t> IndexOf(const Eigen::Vector2d& point) const;
  Eigen::Vector2d CentreOf(std::size_t index) const;
  // Calls `visit` with every cell whose centre lies within radius_m of the point.
  void ForCellsWithin(const Eigen::Vector2d& point, double radius_m, const std::function<void(std::size_t)>& visit) const;
  // Cuts a cell path to straight legs that stay passable.
  std::vector<Eigen::Vector2d> Straighten(const std::vector<Eigen::Vector2d>& path) const;

  double resolution_ = 0.05;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();  // corner of the first cell
  int32_t width_ = 0, height_ = 0;
  std::vector<uint8_t> passable_;
};

}  // namespace semap

#endif  // SEMAP_CORE_MAPPING_FREE_SPACE_H_
