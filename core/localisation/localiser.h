#ifndef SEMAP_CORE_LOCALISATION_LOCALISER_H_
#define SEMAP_CORE_LOCALISATION_LOCALISER_H_

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"
#include "core/mapping/distance_field.h"
#include "core/mapping/occupancy_grid.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// The map-frame centres of a grid's free cells: where a robot can be.
std::vector<Eigen::Vector2d> FreeCellCentres(const OccupancyGrid& grid);

// Global localisation of a session's odometry frame in the static map, thesis 3.4.2: a
// fixed number of endpoints drawn at random from the last several scans; hypotheses of
// the map-from-odometry transform drawn uniformly over free space (to start and to escape
// local minima) and normally around the current best; each scored with a likelihood
// field on the map's distance transform (Thrun, Burgard and Fox 2005, 6.4); the best kept.
// Once it has converged it goes on tracking, because raw odometry drifts (the thesis's
// input was a local SLAM, whose frame holds still; ours may be wheel odometry): each
// update then searches around the odometry's prediction, on a short window of scans,
// with a mild prior toward the prediction, and a random look-alike must beat the
// tracked pose by a margin to take over.
class Localiser {
 public:
  struct Options {
    std::size_t endpoints = 300;              // drawn per update from the kept scans
    // "The past laser end-points and the new ones": more distant points make local minima
    // rarer (thesis 3.4.2).
    std::size_t scans_kept = 50;
    // ...but only those taken within this much odometry travel of the newest scan: raw
    // wheel odometry bends by degrees over a few metres, and points placed by it from
    // further back no longer agree with the newest scan (mit-csail.clf).
    double window_path_m = 2.0;
    // Once localised, tracking draws its endpoints from a shorter window still: the
    // odometry's prediction stands in for the distinctiveness of many scans, and the
    // newest scan alone scores about 0.9 at its true pose where a window bent by
    // odometry error can pull the estimate degrees off it.
    double tracking_window_path_m = 0.25;
    double tracking_window_turn_rad = 0.02;
    double newest_share = 0.5;  // of the endpoints, drawn from the newest scan alone
    std::size_t uniform_particles = 2000;     // per update, while not localised
    std::size_t uniform_when_localised = 30;  // per update once localised: escape hatch
    std::size_t gaussian_particles = 200;     // per round, around the best
    double gaussian_sigma_m = 0.10;           // first round; each next round a quarter
    double gaussian_sigma_rad = 0.05;
    double searching_scale = 3.0;             // wider first round while not localised
    // While tracking, the first round also widens with the odometry step since the last
    // update, for wheel odometry errs in proportion to the motion.
    double sigma_per_metre = 0.2;
    double sigma_per_radian = 1.0;
    // A round wider in heading than the searching round gets proportionally more
    // hypotheses, up to this many times gaussian_particles.
    double max_widening = 8.0;
    // Once localised, a hypothesis drawn at random replaces the tracked one only if it
    // scores this much better.
    double switch_margin = 0.15;
    // While tracking, a hypothesis one first-round width away from the odometry's
    // prediction pays this much score, half of it per unit of squared distance.
    double prior_weight = 0.05;
    double likelihood_sigma_m = 0.10;         // the likelihood field's width
    // Mean endpoint likelihood that counts as a match: a true match scores about 0.9,
    // partial matches in repetitive buildings 0.4 to 0.6.
    double localised_score = 0.75;
    int confirmations = 20;                   // consecutive updates above it to be localised
    // With a guess, uniform hypotheses wait this many updates for the guess to match: a
    // robot that knows roughly where it is should not be pulled across the building by a
    // look-alike corridor.
    int guess_patience = 30;
    uint64_t seed = 1;
  };

  struct Estimate {
    Pose2 map_from_odom;
    double score = 0.0;      // mean likelihood of the endpoints under the best hypothesis
    bool localised = false;
  };

  explicit Localiser(const Options& options);

  // A prior for the transform (a robot that knows roughly where it started).
  void SetGuess(const Pose2& map_from_odom);

  // One update with a new scan taken at odom_from_robot. `free_cells` (from
  // FreeCellCentres) are where uniform hypotheses are drawn.
  Estimate Update(const Pose2& odom_from_robot, const LaserScan& scan, const DistanceField& field,
                  const std::vector<Eigen::Vector2d>& free_cells);

  const Estimate& estimate() const { return estimate_; }

  // The mean likelihood of `points` (odometry frame) under map_from_odom.
  double Score(const Pose2& map_from_odom, const std::vector<Eigen::Vector2d>& points,
               const DistanceField& field) const;

 private:
  // options_.endpoints drawn at random from the kept scans taken within this much odometry
  // travel and turning of the newest.
  std::vector<Eigen::Vector2d> DrawEndpoints(double within_path_m, double within_turn_rad);

  Options options_;
  std::mt19937_64 rng_;
  struct KeptScan {
    std::vector<Eigen::Vector2d> endpoints;  // odometry frame
    double path_m;                           // odometry travel from the session's start
    double turn_rad;                         // odometry turning from the session's start
  };
  std::deque<KeptScan> scans_;
  std::optional<Pose2> last_odom_;
  Pose2 last_step_;  // odometry motion between the last two updates, robot frame
  double path_m_ = 0.0;
  double turn_rad_ = 0.0;
  std::optional<Pose2> best_;
  Estimate estimate_;
  int streak_ = 0;
  int updates_ = 0;
  bool guessed_ = false;
};

}  // namespace semap

#endif  // SEMAP_CORE_LOCALISATION_LOCALISER_H_
