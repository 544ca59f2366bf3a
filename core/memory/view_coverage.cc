#include "core/memory/view_coverage.h"

#include <bit>
#include <cmath>
#include <numbers>

namespace semap {
namespace {

constexpr double kSectorWidth = 2 * std::numbers::pi / kViewSectors;

}  // namespace

int SectorOf(double bearing) {
  double a = std::fmod(bearing, 2 * std::numbers::pi);
  if (a < 0) a += 2 * std::numbers::pi;
  const int sector = static_cast<int>(a / kSectorWidth);
  return sector >= kViewSectors ? kViewSectors - 1 : sector;  // a == 2 pi by rounding
}

double SectorMiddle(int sector) { return (sector + 0.5) * kSectorWidth; }

ViewSectors SectorsSeenFrom(const Eigen::Vector2d& centre, const std::vector<Eigen::Vector2d>& robot_positions,
                            double min_distance_m) {
  ViewSectors sectors = 0;
  for (const Eigen::Vector2d& robot : robot_positions) {
    const Eigen::Vector2d d = robot - centre;
    if (!(d.norm() >= min_distance_m)) continue;
    sectors |= ViewSectors{1} << SectorOf(std::atan2(d.y(), d.x()));
  }
  return sectors;
}

int SectorCount(ViewSectors sectors) { return std::popcount(sectors & kAllViewSectors); }

double SeenShare(ViewSectors sectors) { return static_cast<double>(SectorCount(sectors)) / kViewSectors; }

}  // namespace semap
