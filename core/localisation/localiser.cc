#include "core/localisation/localiser.h"

#include <cmath>
#include <numbers>

#include "core/sensors/scan_points.h"

namespace semap {

std::vector<Eigen::Vector2d> FreeCellCentres(const OccupancyGrid& grid) {
  std::vector<Eigen::Vector2d> centres;
  const float p = grid.options().free_probability;
  const float free_below = std::log(p / (1.0f - p));
  constexpr int kSide = OccupancyGrid::kTileSide;
  for (const OccupancyGrid::TileKey& key : grid.TileKeys()) {
    const OccupancyGrid::TileCells& cells = *grid.FindTile(key);
    for (int i = 0; i < OccupancyGrid::kTileCells; ++i) {
      if (cells[i] < free_below) centres.push_back(grid.CellCentre({key.tx * kSide + i % kSide, key.ty * kSide + i / kSide}));
    }
  }
  return centres;
}

Localiser::Localiser(const Options& options) : options_(options), rng_(options.seed) {}

void Localiser::SetGuess(const Pose2& map_from_odom) {
  best_ = map_from_odom;
  guessed_ = true;
  estimate_.map_from_odom = map_from_odom;
}

double Localiser::Score(const Pose2& map_from_odom, const std::vector<Eigen::Vector2d>& points,
                        const DistanceField& field) const {
  if (points.empty()) return 0.0;
  const double c = std::cos(map_from_odom.theta), s = std::sin(map_from_odom.theta);
  const double inverse_two_sigma2 = 1.0 / (2.0 * options_.likelihood_sigma_m * options_.likelihood_sigma_m);
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points) {
    const Eigen::Vector2d m(map_from_odom.x + c * p.x() - s * p.y(), map_from_odom.y + s * p.x() + c * p.y());
    const double d = field.Distance(m);
    sum += std::exp(-d * d * inverse_two_sigma2);
  }
  return sum / static_cast<double>(points.size());
}

Localiser::Estimate Localiser::Update(const Pose2& odom_from_robot, const LaserScan& scan, const DistanceField& field,
                                      const std::vector<Eigen::Vector2d>& free_cells) {
  scans_.push_back(ScanEndpoints(scan, odom_from_robot));
  while (scans_.size() > options_.scans_kept) scans_.pop_front();

  // A fixed number of endpoints, drawn at random over the kept scans.
  std::size_t total = 0;
  for (const auto& scan_points : scans_) total += scan_points.size();
  std::vector<Eigen::Vector2d> points;
  if (total > 0) {
    std::uniform_int_distribution<std::size_t> pick(0, total - 1);
    for (std::size_t k = 0; k < options_.endpoints; ++k) {
      std::size_t i = pick(rng_);
      for (const auto& scan_points : scans_) {
        if (i < scan_points.size()) {
          points.push_back(scan_points[i]);
          break;
        }
        i -= scan_points.size();
      }
    }
  }

  double best_score = best_ ? Score(*best_, points, field) : -1.0;
  auto consider = [&](const Pose2& hypothesis) {
    const double score = Score(hypothesis, points, field);
    if (score > best_score) {
      best_score = score;
      best_ = hypothesis;
    }
  };
  // Uniform hypotheses: the robot at a random free cell with a random heading.
  ++updates_;
  const bool trusting_guess = guessed_ && !estimate_.localised && updates_ <= options_.guess_patience;
  // Searching in earnest while not localised, and also when a localised match sags: a
  // look-alike place holds for a while before the scans contradict it.
  const bool matching = estimate_.localised && estimate_.score >= options_.localised_score;
  const std::size_t uniform = trusting_guess ? 0
                              : matching     ? options_.uniform_when_localised
                                             : options_.uniform_particles;
  const Pose2 robot_from_odom = odom_from_robot.Inverse();
  if (!free_cells.empty()) {
    std::uniform_int_distribution<std::size_t> cell(0, free_cells.size() - 1);
    std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
    for (std::size_t k = 0; k < uniform; ++k) {
      const Eigen::Vector2d at = free_cells[cell(rng_)];
      consider(Pose2{at.x(), at.y(), heading(rng_)} * robot_from_odom);
    }
  }
  std::normal_distribution<double> unit(0.0, 1.0);
  // Gaussian hypotheses around the best, in rounds of narrowing width: the first finds
  // the basin, the last reaches the map's resolution. They perturb where the best puts the
  // robot now, turning about the robot: turning the transform about the odometry origin
  // instead would swing the robot by metres when odometry reads hundreds of metres
  // (mit-csail.clf starts at x = 576 m).
  const double widest = estimate_.localised ? 1.0 : options_.searching_scale;
  for (double scale : {widest, 0.25, 0.0625}) {
    if (!best_) break;
    const Pose2 robot_in_map = *best_ * odom_from_robot;
    for (std::size_t k = 0; k < options_.gaussian_particles; ++k) {
      const Pose2 moved{robot_in_map.x + scale * options_.gaussian_sigma_m * unit(rng_),
                        robot_in_map.y + scale * options_.gaussian_sigma_m * unit(rng_),
                        NormaliseAngle(robot_in_map.theta + scale * options_.gaussian_sigma_rad * unit(rng_))};
      consider(moved * robot_from_odom);
    }
  }
  if (!best_) return estimate_;
  streak_ = best_score >= options_.localised_score ? streak_ + 1 : 0;
  estimate_ = {*best_, best_score, estimate_.localised ? best_score >= options_.localised_score * 0.6
                                                       : streak_ >= options_.confirmations};
  return estimate_;
}

}  // namespace semap
