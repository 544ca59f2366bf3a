#ifndef SEMAP_CORE_LOCALISATION_LOCALISER_H_
#define SEMAP_CORE_LOCALISATION_LOCALISER_H_

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose2.h"
#include "core/localisation/scan_matcher.h"
#include "core/mapping/distance_field.h"
#include "core/mapping/free_cells.h"
#include "core/mapping/occupancy_grid.h"
#include "core/sensors/sensor_frame.h"

namespace semap {

// The first of `points` in each square of side voxel_m (all of them when it is 0): a
// surface then counts by its length, not by how many beams happen to hit it.
std::vector<Eigen::Vector2d> VoxelThinned(const std::vector<Eigen::Vector2d>& points, double voxel_m);

// Global localisation of a session's odometry frame in the static map, thesis 3.4.2: a
// fixed number of endpoints drawn at random from the last several scans; hypotheses of
// the map-from-odometry transform drawn uniformly over free space (to start and to escape
// local minima) and normally around the current best; each scored with a likelihood
// field on the map's distance transform (Thrun, Burgard and Fox 2005, 6.4). The best and
// a rival (the best distinct hypothesis) are kept: while the rival scores about as well,
// the place is ambiguous (a symmetric hall, look-alike rooms) and the session is not
// localised, however well the best matches; unless the same best has led it steadily for
// many updates. A best that could be a match is also probed by its own neighbours, so that
// a featureless corridor's length, or its other direction, counts as a rival.
//
// Once localised it goes on tracking, because raw odometry drifts (the thesis's input was
// a local SLAM, whose frame holds still; ours may be wheel odometry): each update predicts
// the pose by the odometry, searches around it by sampling only when the step was too big
// for the prediction to be near, and then matches the newest scan to the map by
// Gauss-Newton (ScanMatcher) under a prior as wide as the odometry's error, so that
// heading and position errors shrink rather than follow the odometry. Continuity: a
// hypothesis drawn at random elsewhere must beat the tracked pose by a margin for many
// consecutive updates, moving with the odometry all along, before the estimate jumps to
// it; a tracked pose that matches poorly for many updates is lost (a kidnap), reported
// as not localised, and the search starts again.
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
    // scores this much better for this many consecutive updates.
    double switch_margin = 0.15;
    int switch_confirmations = 15;
    // Tracking: the newest scan's endpoints matched to the map (at most this many, evenly
    // spread over the beams), under a prior whose sigmas grow with the odometry step.
    ScanMatcher::Options matcher;
    std::size_t matched_points = 400;
    // ...one per square of this side first: a thing close to the laser is hit by many
    // beams, and counted by beams it outvoted the walls around it (an armchair put where
    // the map holds a box dragged a SICK's robot 0.2 m: office, seed 5, 0.92 of frames
    // within 10 cm and 2 degrees unthinned, 0.98 with 5 cm squares, 1.0 with 10 cm). Wider
    // squares also thin what little fixes a corridor's length (its end wall, door jambs),
    // and 3 % of odometry scale error then carries the robot along it: 10 cm squares cost
    // the corridor with a SICK 0.01 to 0.08 of its frames.
    double matched_voxel_m = 0.05;
    // An endpoint on a cell known free and further than this from the walls is something
    // that moved there, left out of the match (with a grid given to Update).
    double moving_clearance_m = 0.1;
    double prior_sigma_m = 0.005;
    double prior_sigma_per_metre = 0.1;
    double prior_sigma_rad = 0.003;
    double prior_sigma_rad_per_rad = 0.2;
    double prior_sigma_rad_per_metre = 0.05;
    // An odometry step longer or turning more than this (a robot that sends a frame every
    // metre or two) is searched by sampling before it is matched: the prediction may be
    // outside the matcher's basin.
    double sampled_step_m = 0.25;
    double sampled_step_rad = 0.1;
    // The session that defines the map matches a scan only once the odometry has moved
    // this far or turned this much since its last match (UpdateMapping): a robot standing
    // still would otherwise random-walk away from its map a millimetre per frame, and
    // carry its map along.
    double mapping_step_m = 0.05;
    double mapping_step_rad = 0.02;
    // ...and takes the match only if the scan scores this much better there than where
    // the odometry puts it: odometry that is exact, or poses already corrected by a SLAM,
    // must not be moved by a map still half built (its walls end where the robot has not
    // yet looked). Taking every match walked a SICK's 180 degrees along a plain hall
    // (semap-eval localisation: 0.44 of the second session placed); 0.02 took almost
    // none, and 2 degrees per metre of heading drift stayed 2.9 m; 0.002 cut it to 0.9 m
    // and the house's 2 % noise from 5 to 3 cm. A step longer than sampled_step_m /
    // sampled_step_rad is not matched: on a map half built it is the odometry's.
    double mapping_min_gain = 0.002;
    // Tracking learns the odometry's scale from steps the scan fixes along their length
    // (the scan's information along the step at least scale_min_share of its trace), with
    // a memory of scale_memory_m of travel, once scale_min_path_m were sampled, within
    // max_scale_error of 1; a corridor then carries the robot by the corrected odometry.
    double scale_min_step_m = 0.02;
    double scale_min_share = 0.2;
    double scale_memory_m = 20.0;
    double scale_min_path_m = 3.0;
    double max_scale_error = 0.1;
    // A tracked pose scoring under lost_score for this many consecutive updates is lost.
    double lost_score = 0.45;
    int lost_updates = 10;
    // Ambiguity: a rival more than distinct_m or distinct_rad from the best (robot poses)
    // that scores within ambiguity_margin of it keeps the session from being localised.
    double distinct_m = 1.0;
    double distinct_rad = 0.5;
    double ambiguity_margin = 0.02;
    // ...unless the same best has led the rival in each of the last lead_updates updates,
    // by mean_lead on average (each lead counted up to ambiguity_margin): a hall that only
    // one pillar tells from its mirror image leads by 0.01 to 0.05 (the pillar's share of
    // the endpoints), never by 0.02 for twenty updates running, and stayed ambiguous for
    // half a minute; a truly symmetric room leads by 0 (or by noise, which changes sign).
    int lead_updates = 20;
    double mean_lead = 0.01;
    // A best that could be a match is also challenged by its neighbours: the robot put
    // probe_m away in each of `probes` directions, each refined. Where the scans leave a
    // direction unconstrained (a featureless corridor's length) a neighbour refines to a
    // rival as good as the best, and the place is ambiguous: uniform draws alone rarely
    // land in the same corridor, and a sparse robot in aces-corrected.log was placed in
    // the wrong one, 16 m off, after four matches over 6 m.
    int probes = 8;
    double probe_m = 1.5;
    // ...and by the robot turned where it stands, by each multiple of a turn over
    // turned_probes + 1 (3: a quarter, a half, three quarters): a corridor looks the same
    // driven either way, and the sparse robot of aces-corrected.log was placed facing
    // backwards, 3 m off and running away from the truth.
    int turned_probes = 3;
    // The same best is probed again only once the robot has moved probe_every_m or turned
    // probe_every_rad since its last probing. A probing is probes + turned_probes
    // refinements, most of a searching update's, and a dense robot's next scan adds a
    // centimetre of view: probed again at once, the neighbours refine to the places they
    // refined to before. The rival they found is refined every update with the rest.
    double probe_every_m = 0.1;
    double probe_every_rad = 0.1;
    // While tracking, a hypothesis one first-round width away from the odometry's
    // prediction pays this much score, half of it per unit of squared distance.
    double prior_weight = 0.05;
    double likelihood_sigma_m = 0.10;         // the likelihood field's width
    // Mean endpoint likelihood that counts as a match: a true match scores about 0.9,
    // partial matches in repetitive buildings 0.4 to 0.6.
    double localised_score = 0.75;
    // Updates above it to be localised, while the same best stays unambiguous and scores
    // at least lost_score in between: a dip under localised_score neither counts nor breaks
    // the run (a sparse robot found in aces-corrected.log scored 0.61 to 0.87 at its true
    // place, and needing 4 in a row took it 30 updates, 45 m, to be localised).
    int confirmations = 20;
    // ...or at least min_confirmations of them spread over this much odometry travel: a
    // robot that sends a frame every metre or two matches across as much ground in a few.
    double confirmation_path_m = 6.0;
    int min_confirmations = 4;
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
    bool ambiguous = false;  // a distinct rival matches about as well
  };

  explicit Localiser(const Options& options);

  // A prior for the transform (a robot that knows roughly where it started).
  void SetGuess(const Pose2& map_from_odom);
  // Tracking again from a transform the session was localised at when it was stored (the
  // server restarted): it is not searched for again, which would leave its first frames
  // unplaced; a transform the scans no longer confirm is lost as any tracked one is
  // (lost_updates), and searched for from there.
  void ResumeTracking(const Pose2& map_from_odom);

  // One update with a new scan taken at odom_from_robot. `free_cells` (the
  // map's, FreeCells) are where uniform hypotheses are drawn. With `grid` (the map the
  // field was made from), tracking leaves out of the match the endpoints that land on
  // cells the map knows free, away from its walls: a person walking ahead of the robot
  // would otherwise drag it along.
  Estimate Update(const Pose2& odom_from_robot, const LaserScan& scan, const DistanceField& field,
                  const FreeCells& free_cells, const OccupancyGrid* grid = nullptr);

  // One update of the session that defines the map: its odometry frame is the map frame
  // at the start, and each scan is matched to the map built so far (`field`, `grid`) from
  // the odometry's prediction, so that the odometry's drift is not written into the map
  // (the thesis builds its static map with a SLAM limited to one run, 3.4.2). There is no
  // search and no jump: where the map does not constrain the pose (an empty map, new
  // ground, a corridor's length), the odometry's prediction stands.
  Estimate UpdateMapping(const Pose2& odom_from_robot, const LaserScan& scan, const DistanceField& field,
                         const OccupancyGrid* grid = nullptr);

  const Estimate& estimate() const { return estimate_; }
  // How many times a searching best was probed (each probing costs probes + turned_probes
  // refinements).
  int probings() const { return probings_; }

  // The mean likelihood of `points` (odometry frame) under map_from_odom.
  double Score(const Pose2& map_from_odom, const std::vector<Eigen::Vector2d>& points,
               const DistanceField& field) const;
  // The same score when it is above `floor`; otherwise a value not above `floor`, found
  // without looking up every point (a search only keeps poses that beat its best).
  double ScoreAbove(const Pose2& map_from_odom, const std::vector<Eigen::Vector2d>& points,
                    const DistanceField& field, double floor) const;

 private:
  // Summed likelihoods differ from their exact sum by rounding far below this.
  static constexpr double kScoreSlack = 1e-9;
  // options_.endpoints drawn at random from the kept scans taken within this much odometry
  // travel and turning of the newest.
  std::vector<Eigen::Vector2d> DrawEndpoints(double within_path_m, double within_turn_rad);
  // Gaussian hypotheses around `start`, in rounds of narrowing width; the best and its
  // score. `prior_weight` > 0 keeps the search near where `start` puts the robot.
  std::pair<Pose2, double> Refine(Pose2 start, double widest_m, double widest_rad, double prior_weight,
                                  const Pose2& odom_from_robot, const std::vector<Eigen::Vector2d>& points,
                                  const DistanceField& field);
  // The best of `count` uniform hypotheses over free space, if any. When the best scores
  // no more than `wanted_above` (which the caller then has no use for), its score is only
  // a bound: hypotheses that cannot pass it are not scored in full.
  std::optional<std::pair<Pose2, double>> DrawUniform(
      std::size_t count, const Pose2& odom_from_robot, const std::vector<Eigen::Vector2d>& points,
      const DistanceField& field, const FreeCells& free_cells,
      double wanted_above = -std::numeric_limits<double>::infinity());
  // Keeps the scan (odometry frame) and the odometry step since the last update.
  void Remember(const Pose2& odom_from_robot, const LaserScan& scan);
  // The two modes of Update.
  void Search(const Pose2& odom_from_robot, const DistanceField& field, const FreeCells& free_cells);
  void Track(const Pose2& odom_from_robot, const LaserScan& scan, const DistanceField& field,
             const FreeCells& free_cells, const OccupancyGrid* grid);
  // Tracking's match of the newest scan, from the odometry's prediction.
  // `may_sample`: a big odometry step is searched by sampling first.
  struct NewestMatch {
    Pose2 map_from_odom;
    double score = 0.0;
    Eigen::Matrix3d information;  // what the scan alone fixed (ScanMatcher::Result)
  };
  NewestMatch MatchNewest(const Pose2& map_from_odom, const Pose2& odom_from_robot, const LaserScan& scan,
                          const DistanceField& field, const OccupancyGrid* grid, bool may_sample = true);
  // Tracking: one sample of the odometry's scale, from the robot's last pose, its match and
  // the match's information.
  void LearnOdometryScale(const Pose2& previous_robot, const Pose2& matched_robot,
                          const Eigen::Matrix3d& information);
  // A random hypothesis that keeps beating the tracked one, moving with the odometry.
  void Challenge(const Pose2& odom_from_robot, const DistanceField& field,
                 const FreeCells& free_cells);
  bool Distinct(const Pose2& a, const Pose2& b, const Pose2& odom_from_robot) const;
  // Sorts `candidates` (hypotheses and their scores), makes the first the best and the
  // first distinct from it the rival (none: -1); their scores.
  std::pair<double, double> PickBestAndRival(std::vector<std::pair<Pose2, double>>& candidates,
                                             const Pose2& odom_from_robot);
  // Searching: whether a rival `lead` behind the best (ambiguity_margin when there is
  // none) leaves the place ambiguous, given the leads before; `same_best`: the best is
  // the last update's best, refined.
  bool Ambiguous(double lead, bool same_best);
  // The hypotheses whose robot stands probe_m from where `best` puts it, one per probe,
  // and those turned where it stands.
  std::vector<Pose2> Probes(const Pose2& best, const Pose2& odom_from_robot) const;
  // Whether best_ is due to be probed: a new best, or enough travel since the last probing.
  bool ProbeDue(const Pose2& odom_from_robot) const;

  Options options_;
  std::mt19937_64 rng_;
  struct KeptScan {
    std::vector<Eigen::Vector2d> endpoints;  // odometry frame
    double path_m;                           // odometry travel from the session's start
    double turn_rad;                         // odometry turning from the session's start
  };
  std::deque<KeptScan> scans_;
  std::optional<Pose2> last_odom_;
  std::optional<Pose2> last_mapping_odom_;  // UpdateMapping: the odometry at its last match
  Pose2 last_step_;  // odometry motion between the last two updates, robot frame
  double path_m_ = 0.0;
  double turn_rad_ = 0.0;
  std::optional<Pose2> best_;
  std::optional<Pose2> rival_;       // searching: the best hypothesis distinct from best_
  std::optional<Pose2> challenger_;  // tracking: a hypothesis that beat the tracked one
  int challenger_streak_ = 0;
  int poor_streak_ = 0;              // tracking: consecutive updates under lost_score
  double odometry_scale_ = 1.0;      // tracking: what the odometry's metre really is
  double scale_moved_ = 0.0, scale_odometry_ = 0.0, scale_path_m_ = 0.0;
  ScanMatcher matcher_;
  Estimate estimate_;
  int streak_ = 0;
  int lead_updates_ = 0;   // searching: consecutive updates the same best led its rival
  double lead_sum_ = 0.0;  // ...and their leads, each up to ambiguity_margin
  double streak_start_path_m_ = 0.0;
  int updates_ = 0;
  bool guessed_ = false;
  // Searching: the best when it was last probed, and the odometry's travel then.
  std::optional<Pose2> probed_;
  double probed_path_m_ = 0.0, probed_turn_rad_ = 0.0;
  int probings_ = 0;
};

}  // namespace semap

#endif  // SEMAP_CORE_LOCALISATION_LOCALISER_H_
