#include "core/localisation/localiser.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>

#include "core/sensors/scan_points.h"

namespace semap {

std::vector<Eigen::Vector2d> FreeCellCentres(const OccupancyGrid& grid) {
  std::vector<Eigen::Vector2d> centres;
  const float free_below = grid.free_log_odds();
  grid.ForEachStoredCell([&](const CellIndex& cell, float log_odds) {
    if (log_odds < free_below) centres.push_back(grid.CellCentre(cell));
  });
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

std::vector<Eigen::Vector2d> Localiser::DrawEndpoints(double within_path_m, double within_turn_rad) {
  // The newest scan always counts, however far it turned from the one before.
  auto first = scans_.end() - 1;
  while (first != scans_.begin() && path_m_ - (first - 1)->path_m <= within_path_m &&
         turn_rad_ - (first - 1)->turn_rad <= within_turn_rad) {
    --first;
  }
  std::vector<Eigen::Vector2d> points;
  points.reserve(options_.endpoints);
  // A share of the endpoints comes from the newest scan alone, so that older scans placed
  // by odometry that stalled or slipped cannot outvote what the robot sees now.
  const std::vector<Eigen::Vector2d>& newest = scans_.back().endpoints;
  const auto from_newest = static_cast<std::size_t>(options_.newest_share * static_cast<double>(options_.endpoints));
  if (!newest.empty()) {
    std::uniform_int_distribution<std::size_t> pick(0, newest.size() - 1);
    for (std::size_t k = 0; k < from_newest; ++k) points.push_back(newest[pick(rng_)]);
  }
  std::size_t total = 0;
  for (auto it = first; it != scans_.end(); ++it) total += it->endpoints.size();
  if (total == 0) return points;
  std::uniform_int_distribution<std::size_t> pick(0, total - 1);
  while (points.size() < options_.endpoints) {
    std::size_t i = pick(rng_);
    for (auto it = first; it != scans_.end(); ++it) {
      if (i < it->endpoints.size()) {
        points.push_back(it->endpoints[i]);
        break;
      }
      i -= it->endpoints.size();
    }
  }
  return points;
}

Localiser::Estimate Localiser::Update(const Pose2& odom_from_robot, const LaserScan& scan, const DistanceField& field,
                                      const std::vector<Eigen::Vector2d>& free_cells) {
  last_step_ = last_odom_ ? last_odom_->Inverse() * odom_from_robot : Pose2{};
  path_m_ += last_step_.translation().norm();
  turn_rad_ += std::abs(last_step_.theta);
  last_odom_ = odom_from_robot;
  scans_.push_back({ScanEndpoints(scan, odom_from_robot), path_m_, turn_rad_});
  while (scans_.size() > options_.scans_kept || path_m_ - scans_.front().path_m > options_.window_path_m) {
    scans_.pop_front();
  }
  const std::vector<Eigen::Vector2d> points =
      estimate_.localised ? DrawEndpoints(options_.tracking_window_path_m, options_.tracking_window_turn_rad)
                          : DrawEndpoints(options_.window_path_m, std::numeric_limits<double>::infinity());

  ++updates_;
  const Pose2 robot_from_odom = odom_from_robot.Inverse();
  std::normal_distribution<double> unit(0.0, 1.0);
  // Gaussian hypotheses around `start`, in rounds of narrowing width: the first finds the
  // basin, the last reaches the map's resolution. They perturb where `start` puts the robot
  // now, turning about the robot: turning the transform about the odometry origin instead
  // would swing the robot by metres when odometry reads hundreds of metres (mit-csail.clf
  // starts at x = 576 m).
  // `prior_weight` > 0 keeps the search near where `start` puts the robot: along a
  // featureless corridor every offset scores alike, and without a prior the best of many
  // random offsets walks away from what the odometry says.
  auto refine = [&](Pose2 start, double widest_m, double widest_rad, double prior_weight) {
    const Pose2 predicted = start * odom_from_robot;
    auto objective = [&](const Pose2& robot_in_map, double score) {
      const double dx = (robot_in_map.translation() - predicted.translation()).norm() / widest_m;
      const double dtheta = NormaliseAngle(robot_in_map.theta - predicted.theta) / widest_rad;
      return score - prior_weight * 0.5 * (dx * dx + dtheta * dtheta);
    };
    double start_score = Score(start, points, field);
    double start_objective = start_score;
    // A wide first round (a big odometry step) takes more rounds to narrow to the finest.
    const double finest_m = options_.gaussian_sigma_m / 16.0, finest_rad = options_.gaussian_sigma_rad / 16.0;
    for (double scale = 1.0; scale * widest_m >= finest_m * 0.99 || scale * widest_rad >= finest_rad * 0.99; scale /= 4.0) {
      const Pose2 robot_in_map = start * odom_from_robot;
      // A round as wide as a sharp odometry turn holds more poses than the usual number
      // of hypotheses can sample; it gets more, in proportion, up to a limit.
      const double volume = std::max(1.0, scale * widest_rad / (options_.searching_scale * options_.gaussian_sigma_rad));
      const auto hypotheses = static_cast<std::size_t>(options_.gaussian_particles * std::min(volume, options_.max_widening));
      for (std::size_t k = 0; k < hypotheses; ++k) {
        const Pose2 moved{robot_in_map.x + scale * widest_m * unit(rng_), robot_in_map.y + scale * widest_m * unit(rng_),
                          NormaliseAngle(robot_in_map.theta + scale * widest_rad * unit(rng_))};
        const Pose2 hypothesis = moved * robot_from_odom;
        const double score = Score(hypothesis, points, field);
        const double value = objective(moved, score);
        if (value > start_objective) {
          start_objective = value;
          start_score = score;
          start = hypothesis;
        }
      }
    }
    return std::pair{start, start_score};
  };

  // Uniform hypotheses: the robot at a random free cell with a random heading.
  const bool trusting_guess = guessed_ && !estimate_.localised && updates_ <= options_.guess_patience;
  const std::size_t uniform = trusting_guess ? 0
                              : estimate_.localised ? options_.uniform_when_localised
                                                    : options_.uniform_particles;
  std::optional<Pose2> drawn;
  double drawn_score = -1.0;
  if (!free_cells.empty()) {
    std::uniform_int_distribution<std::size_t> cell(0, free_cells.size() - 1);
    std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
    for (std::size_t k = 0; k < uniform; ++k) {
      const Eigen::Vector2d at = free_cells[cell(rng_)];
      const Pose2 hypothesis = Pose2{at.x(), at.y(), heading(rng_)} * robot_from_odom;
      const double score = Score(hypothesis, points, field);
      if (score > drawn_score) {
        drawn_score = score;
        drawn = hypothesis;
      }
    }
  }

  double best_score = -1.0;
  if (estimate_.localised) {
    // Tracking: the odometry since the last update predicts the pose; the search around it
    // widens with how far and how much the robot turned, since odometry errs in proportion.
    const Pose2 step = last_step_;
    const double widest_m = options_.gaussian_sigma_m + options_.sigma_per_metre * step.translation().norm();
    const double widest_rad = options_.gaussian_sigma_rad + options_.sigma_per_radian * std::abs(step.theta);
    std::tie(best_, best_score) = refine(*best_, widest_m, widest_rad, options_.prior_weight);
    // A look-alike place drawn at random must beat the tracked pose by a margin: a short
    // window of points often matches a repetitive building nearly as well somewhere else.
    if (drawn && drawn_score > best_score + options_.switch_margin) {
      std::tie(best_, best_score) = refine(*drawn, options_.gaussian_sigma_m, options_.gaussian_sigma_rad, 0.0);
    }
  } else {
    // Searching: the incumbent (the last tracked pose, when tracking was just lost) and the
    // best uniform draw are each refined, and the better kept: comparing them before
    // refining would favour whichever happened to land nearer its basin's floor.
    const double scale = options_.searching_scale;
    if (best_) {
      std::tie(best_, best_score) =
          refine(*best_, scale * options_.gaussian_sigma_m, scale * options_.gaussian_sigma_rad, 0.0);
    }
    if (drawn) {
      const auto [pose, score] =
          refine(*drawn, scale * options_.gaussian_sigma_m, scale * options_.gaussian_sigma_rad, 0.0);
      if (score > best_score) {
        best_ = pose;
        best_score = score;
      }
    }
  }
  if (!best_) return estimate_;
  streak_ = best_score >= options_.localised_score ? streak_ + 1 : 0;
  estimate_ = {*best_, best_score, estimate_.localised ? best_score >= options_.localised_score * 0.6
                                                       : streak_ >= options_.confirmations};
  return estimate_;
}

}  // namespace semap
