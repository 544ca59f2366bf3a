#include "core/localisation/localiser.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "core/geometry/motion_step.h"
#include "core/sensors/scan_points.h"

namespace semap {

std::vector<Eigen::Vector2d> VoxelThinned(const std::vector<Eigen::Vector2d>& points, double voxel_m) {
  if (voxel_m <= 0.0) return points;
  // An open-addressing set sized once: a node-based set allocated for every point.
  absl::flat_hash_set<uint64_t> taken;
  taken.reserve(points.size());
  std::vector<Eigen::Vector2d> kept;
  for (const Eigen::Vector2d& p : points) {
    const auto ix = static_cast<int32_t>(std::floor(p.x() / voxel_m));
    const auto iy = static_cast<int32_t>(std::floor(p.y() / voxel_m));
    if (taken.insert((static_cast<uint64_t>(static_cast<uint32_t>(ix)) << 32) | static_cast<uint32_t>(iy)).second) {
      kept.push_back(p);
    }
  }
  return kept;
}

Localiser::Localiser(const Options& options) : options_(options), rng_(options.seed), matcher_(options.matcher) {}

void Localiser::SetGuess(const Pose2& map_from_odom) {
  best_ = map_from_odom;
  probed_.reset();
  guessed_ = true;
  estimate_.map_from_odom = map_from_odom;
}

void Localiser::ResumeTracking(const Pose2& map_from_odom) {
  SetGuess(map_from_odom);
  estimate_.localised = true;
}

double Localiser::Score(const Pose2& map_from_odom, const std::vector<Eigen::Vector2d>& points,
                        const DistanceField& field) const {
  return ScoreAbove(map_from_odom, points, field, -std::numeric_limits<double>::infinity());
}

namespace {

// The mean of `likelihood_of(point)` over the points, or, once even all the remaining
// points at 1 (each adds at most 1) could not lift the sum to `floor_sum`, the bound it
// cannot beat: the rest need not be looked up. A template, so that the per-point lookup
// of either kind inlines into the loop.
template <typename LikelihoodOf>
double MeanLikelihoodAbove(const std::vector<Eigen::Vector2d>& points, double floor_sum, LikelihoodOf likelihood_of) {
  const auto n = static_cast<double>(points.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    sum += likelihood_of(points[i]);
    const auto remaining = static_cast<double>(points.size() - i - 1);
    if (sum + remaining < floor_sum) return (sum + remaining) / n;
  }
  return sum / n;
}

}  // namespace

double Localiser::ScoreAbove(const Pose2& map_from_odom, const std::vector<Eigen::Vector2d>& points,
                             const DistanceField& field, double floor) const {
  if (points.empty()) return 0.0;
  const double c = std::cos(map_from_odom.theta), s = std::sin(map_from_odom.theta);
  // The slack keeps rounding in the sums from cutting a pose that would have won.
  const double floor_sum = floor * static_cast<double>(points.size()) - kScoreSlack;
  // A field that keeps the likelihoods for this sigma is looked up (the same values).
  if (field.likelihood_sigma_m() == options_.likelihood_sigma_m) {
    const DistanceField::LikelihoodCells cells = field.likelihood_cells();
    const double k = cells.cells_per_metre;
    // The pose in cell units: a point's cell is then one multiply-add per axis away.
    const double ck = c * k, sk = s * k;
    const double tx = map_from_odom.x * k - cells.min.x, ty = map_from_odom.y * k - cells.min.y;
    return MeanLikelihoodAbove(points, floor_sum, [&](const Eigen::Vector2d& p) {
      return cells.At(tx + ck * p.x() - sk * p.y(), ty + sk * p.x() + ck * p.y());
    });
  }
  const double inverse_two_sigma2 = 1.0 / (2.0 * options_.likelihood_sigma_m * options_.likelihood_sigma_m);
  return MeanLikelihoodAbove(points, floor_sum, [&](const Eigen::Vector2d& p) {
    const double d = field.Distance({map_from_odom.x + c * p.x() - s * p.y(), map_from_odom.y + s * p.x() + c * p.y()});
    return std::exp(-d * d * inverse_two_sigma2);
  });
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

std::pair<Pose2, double> Localiser::Refine(Pose2 start, double widest_m, double widest_rad, double prior_weight,
                                          const Pose2& odom_from_robot, const std::vector<Eigen::Vector2d>& points,
                                          const DistanceField& field) {
  // Rounds of narrowing width: the first finds the basin, the last reaches the map's
  // resolution. They perturb where `start` puts the robot now, turning about the robot:
  // turning the transform about the odometry origin instead would swing the robot by
  // metres when odometry reads hundreds of metres (mit-csail.clf starts at x = 576 m).
  // Along a featureless corridor every offset scores alike, and without a prior the best
  // of many random offsets walks away from what the odometry says.
  std::normal_distribution<double> unit(0.0, 1.0);
  const Pose2 robot_from_odom = odom_from_robot.Inverse();
  const Pose2 predicted = start * odom_from_robot;
  auto objective = [&](const Pose2& robot_in_map, double score) {
    const double dx = (robot_in_map.translation() - predicted.translation()).norm() / widest_m;
    const double dtheta = NormaliseAngle(robot_in_map.theta - predicted.theta) / widest_rad;
    return score - prior_weight * 0.5 * (dx * dx + dtheta * dtheta);
  };
  double start_score = Score(start, points, field);
  double start_objective = start_score;
  const double finest_m = options_.gaussian_sigma_m / 16.0, finest_rad = options_.gaussian_sigma_rad / 16.0;
  for (double scale = 1.0; scale * widest_m >= finest_m * 0.99 || scale * widest_rad >= finest_rad * 0.99; scale /= 4.0) {
    const Pose2 robot_in_map = start * odom_from_robot;
    // A round as wide as a sharp odometry turn holds more poses than the usual number of
    // hypotheses can sample; it gets more, in proportion, up to a limit.
    const double volume = std::max(1.0, scale * widest_rad / (options_.searching_scale * options_.gaussian_sigma_rad));
    const auto hypotheses = static_cast<std::size_t>(options_.gaussian_particles * std::min(volume, options_.max_widening));
    for (std::size_t k = 0; k < hypotheses; ++k) {
      const Pose2 moved{robot_in_map.x + scale * widest_m * unit(rng_), robot_in_map.y + scale * widest_m * unit(rng_),
                        NormaliseAngle(robot_in_map.theta + scale * widest_rad * unit(rng_))};
      const Pose2 hypothesis = moved * robot_from_odom;
      // The score the hypothesis needs to beat the best so far, given its prior.
      const double needed = start_objective - objective(moved, 0.0);
      const double score = ScoreAbove(hypothesis, points, field, needed);
      const double value = objective(moved, score);
      if (value > start_objective) {
        start_objective = value;
        start_score = score;
        start = hypothesis;
      }
    }
  }
  return {start, start_score};
}

std::optional<std::pair<Pose2, double>> Localiser::DrawUniform(std::size_t count, const Pose2& odom_from_robot,
                                                               const std::vector<Eigen::Vector2d>& points,
                                                               const DistanceField& field,
                                                               const FreeCells& free_cells,
                                                               double wanted_above) {
  if (free_cells.empty() || count == 0) return std::nullopt;
  const Pose2 robot_from_odom = odom_from_robot.Inverse();
  std::uniform_int_distribution<std::size_t> cell(0, free_cells.size() - 1);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  std::optional<std::pair<Pose2, double>> best;
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector2d at = free_cells[cell(rng_)];
    const Pose2 hypothesis = Pose2{at.x(), at.y(), heading(rng_)} * robot_from_odom;
    const double score = ScoreAbove(hypothesis, points, field, std::max(wanted_above, best ? best->second : wanted_above));
    if (!best || score > best->second) best = std::pair{hypothesis, score};
  }
  return best;
}

bool Localiser::Distinct(const Pose2& a, const Pose2& b, const Pose2& odom_from_robot) const {
  const Pose2 robot_a = a * odom_from_robot, robot_b = b * odom_from_robot;
  return (robot_a.translation() - robot_b.translation()).norm() > options_.distinct_m ||
         std::abs(NormaliseAngle(robot_a.theta - robot_b.theta)) > options_.distinct_rad;
}

Localiser::Estimate Localiser::Update(const Pose2& odom_from_robot, const LaserScan& scan, const DistanceField& field,
                                      const FreeCells& free_cells, const OccupancyGrid* grid) {
  Remember(odom_from_robot, scan);
  if (estimate_.localised) {
    Track(odom_from_robot, scan, field, free_cells, grid);
  } else {
    Search(odom_from_robot, field, free_cells);
  }
  return estimate_;
}

Localiser::Estimate Localiser::UpdateMapping(const Pose2& odom_from_robot, const LaserScan& scan,
                                             const DistanceField& field, const OccupancyGrid* grid) {
  Remember(odom_from_robot, scan);
  if (!best_) best_ = Pose2{};
  if (last_mapping_odom_ &&
      !MovedAtLeast(*last_mapping_odom_, odom_from_robot, options_.mapping_step_m, options_.mapping_step_rad)) {
    return estimate_;
  }
  last_mapping_odom_ = odom_from_robot;
  const double predicted_score = Score(*best_, scans_.back().endpoints, field);
  estimate_ = {*best_, predicted_score, true, false};
  // A step too long for the matcher's basin (a robot sending a frame every metre or two)
  // lands mostly on ground the map has not seen: the odometry's pose stands.
  const bool long_step = last_step_.translation().norm() > options_.sampled_step_m ||
                         std::abs(last_step_.theta) > options_.sampled_step_rad;
  if (long_step) return estimate_;
  const auto [matched, score, information] =
      MatchNewest(*best_, odom_from_robot, scan, field, grid, /*may_sample=*/false);
  if (score >= predicted_score + options_.mapping_min_gain) {
    best_ = matched;
    estimate_ = {matched, score, true, false};
  }
  return estimate_;
}

void Localiser::Remember(const Pose2& odom_from_robot, const LaserScan& scan) {
  last_step_ = last_odom_ ? last_odom_->Inverse() * odom_from_robot : Pose2{};
  path_m_ += last_step_.translation().norm();
  turn_rad_ += std::abs(last_step_.theta);
  last_odom_ = odom_from_robot;
  scans_.push_back({ScanEndpoints(scan, odom_from_robot), path_m_, turn_rad_});
  while (scans_.size() > options_.scans_kept || path_m_ - scans_.front().path_m > options_.window_path_m) {
    scans_.pop_front();
  }
  ++updates_;
}

// Searching: the incumbent (the last tracked pose, when tracking was just lost), the rival
// and the best uniform draw are each refined, and the best two distinct ones kept:
// comparing them before refining would favour whichever happened to land nearer its
// basin's floor.
void Localiser::Search(const Pose2& odom_from_robot, const DistanceField& field,
                       const FreeCells& free_cells) {
  const std::vector<Eigen::Vector2d> points = DrawEndpoints(options_.window_path_m, std::numeric_limits<double>::infinity());
  const bool trusting_guess = guessed_ && updates_ <= options_.guess_patience;
  const double wide_m = options_.searching_scale * options_.gaussian_sigma_m;
  const double wide_rad = options_.searching_scale * options_.gaussian_sigma_rad;
  std::vector<std::pair<Pose2, double>> candidates;
  for (const std::optional<Pose2>& start : {best_, rival_}) {
    if (start) candidates.push_back(Refine(*start, wide_m, wide_rad, 0.0, odom_from_robot, points, field));
  }
  if (!trusting_guess) {
    if (auto drawn = DrawUniform(options_.uniform_particles, odom_from_robot, points, field, free_cells)) {
      candidates.push_back(Refine(drawn->first, wide_m, wide_rad, 0.0, odom_from_robot, points, field));
    }
  }
  if (candidates.empty()) return;
  const std::optional<Pose2> previous_best = best_;
  auto [best_score, rival_score] = PickBestAndRival(candidates, odom_from_robot);
  // Probing costs a refinement per probe (eleven by default): only for a best that could
  // be a match, that no rival already makes ambiguous, and that is new or has been
  // carried far enough since its last probing to be seen from elsewhere (ProbeDue).
  if (best_score >= options_.localised_score && (!rival_ || best_score - rival_score >= options_.ambiguity_margin) &&
      ProbeDue(odom_from_robot)) {
    // What was probed around, not what the probes found: a probe that refines to a better
    // place is a new best whose own neighbours are yet to be probed, next update.
    const Pose2 probed_around = *best_;
    for (const Pose2& probe : Probes(probed_around, odom_from_robot)) {
      candidates.push_back(Refine(probe, wide_m, wide_rad, 0.0, odom_from_robot, points, field));
    }
    std::tie(best_score, rival_score) = PickBestAndRival(candidates, odom_from_robot);
    ++probings_;
    probed_ = probed_around;
    probed_path_m_ = path_m_;
    probed_turn_rad_ = turn_rad_;
  }
  const bool same_best = previous_best && !Distinct(*best_, *previous_best, odom_from_robot);
  const bool ambiguous = Ambiguous(rival_ ? best_score - rival_score : options_.ambiguity_margin, same_best);
  // The same best gathers confirmations; an update where it matches only partly (a
  // sparse robot's two scans in a corridor score 0.6 to 0.9 at the truth) neither confirms
  // nor breaks its run, and one where it fails, or where another place is as good, does.
  if (!same_best || ambiguous || best_score < options_.lost_score) streak_ = 0;
  if (best_score >= options_.localised_score && !ambiguous && ++streak_ == 1) streak_start_path_m_ = path_m_;
  const bool localised = streak_ >= options_.confirmations ||
                         (streak_ >= options_.min_confirmations &&
                          path_m_ - streak_start_path_m_ >= options_.confirmation_path_m);
  estimate_ = {*best_, best_score, localised, ambiguous};
  if (localised) {
    rival_.reset();
    probed_.reset();
    challenger_.reset();
    challenger_streak_ = poor_streak_ = 0;
  }
}

std::pair<double, double> Localiser::PickBestAndRival(std::vector<std::pair<Pose2, double>>& candidates,
                                                      const Pose2& odom_from_robot) {
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  best_ = candidates.front().first;
  rival_.reset();
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    if (Distinct(candidates[i].first, *best_, odom_from_robot)) {
      rival_ = candidates[i].first;
      return {candidates.front().second, candidates[i].second};
    }
  }
  return {candidates.front().second, -1.0};
}

std::vector<Pose2> Localiser::Probes(const Pose2& best, const Pose2& odom_from_robot) const {
  const Pose2 robot = best * odom_from_robot;
  const Pose2 robot_from_odom = odom_from_robot.Inverse();
  std::vector<Pose2> probes;
  for (int k = 0; k < options_.probes; ++k) {
    const double bearing = robot.theta + 2.0 * std::numbers::pi * k / options_.probes;
    const Pose2 moved{robot.x + options_.probe_m * std::cos(bearing), robot.y + options_.probe_m * std::sin(bearing),
                      robot.theta};
    probes.push_back(moved * robot_from_odom);
  }
  for (int k = 1; k < options_.turned_probes + 1; ++k) {
    const double turn = 2.0 * std::numbers::pi * k / (options_.turned_probes + 1);
    probes.push_back(Pose2{robot.x, robot.y, NormaliseAngle(robot.theta + turn)} * robot_from_odom);
  }
  return probes;
}

bool Localiser::ProbeDue(const Pose2& odom_from_robot) const {
  return !probed_ || Distinct(*best_, *probed_, odom_from_robot) ||
         path_m_ - probed_path_m_ >= options_.probe_every_m || turn_rad_ - probed_turn_rad_ >= options_.probe_every_rad;
}

bool Localiser::Ambiguous(double lead, bool same_best) {
  if (!same_best || lead <= 0.0) {
    lead_updates_ = 0;
    lead_sum_ = 0.0;
  }
  if (lead > 0.0) {
    ++lead_updates_;
    lead_sum_ += std::min(lead, options_.ambiguity_margin);
  }
  if (lead >= options_.ambiguity_margin) return false;
  return lead_updates_ < options_.lead_updates || lead_sum_ < options_.mean_lead * lead_updates_;
}

Localiser::NewestMatch Localiser::MatchNewest(const Pose2& map_from_odom, const Pose2& odom_from_robot,
                                              const LaserScan& scan, const DistanceField& field,
                                              const OccupancyGrid* grid, bool may_sample) {
  const double step_m = last_step_.translation().norm(), step_rad = std::abs(last_step_.theta);
  Pose2 start = map_from_odom;
  if (may_sample && (step_m > options_.sampled_step_m || step_rad > options_.sampled_step_rad)) {
    // The search widens with how far and how much the robot moved, since odometry errs in
    // proportion; a short window of scans, for older ones carry the odometry's error.
    const std::vector<Eigen::Vector2d> window =
        DrawEndpoints(options_.tracking_window_path_m, options_.tracking_window_turn_rad);
    const double widest_m = options_.gaussian_sigma_m + options_.sigma_per_metre * step_m;
    const double widest_rad = options_.gaussian_sigma_rad + options_.sigma_per_radian * step_rad;
    start = Refine(start, widest_m, widest_rad, options_.prior_weight, odom_from_robot, window, field).first;
  }
  // The newest scan's endpoints in the robot frame, one per voxel, evenly thinned.
  const std::vector<Eigen::Vector2d> all = VoxelThinned(ScanEndpoints(scan, Pose2{}), options_.matched_voxel_m);
  std::vector<Eigen::Vector2d> points;
  const std::size_t stride = std::max<std::size_t>(1, (all.size() + options_.matched_points - 1) / options_.matched_points);
  const Pose2 robot_in_map = start * odom_from_robot;
  for (std::size_t i = 0; i < all.size(); i += stride) {
    if (grid) {
      const Eigen::Vector2d m = robot_in_map * all[i];
      if (grid->State(grid->CellOf(m)) == CellState::kFree && field.Distance(m) > options_.moving_clearance_m) continue;
    }
    points.push_back(all[i]);
  }
  const double sigma_m = options_.prior_sigma_m + options_.prior_sigma_per_metre * step_m;
  const double sigma_rad = options_.prior_sigma_rad + options_.prior_sigma_rad_per_rad * step_rad +
                           options_.prior_sigma_rad_per_metre * step_m;
  const Eigen::Matrix3d prior =
      Eigen::Vector3d(1.0 / (sigma_m * sigma_m), 1.0 / (sigma_m * sigma_m), 1.0 / (sigma_rad * sigma_rad)).asDiagonal();
  const ScanMatcher::Result matched =
      matcher_.Match(points, start * odom_from_robot, map_from_odom * odom_from_robot, prior, field);
  const Pose2 matched_transform = matched.robot_in_map * odom_from_robot.Inverse();
  return {matched_transform, Score(matched_transform, scans_.back().endpoints, field), matched.information};
}

void Localiser::Track(const Pose2& odom_from_robot, const LaserScan& scan, const DistanceField& field,
                      const FreeCells& free_cells, const OccupancyGrid* grid) {
  // Predicted by the odometry's step at the scale its metre has been found to have.
  const Pose2 previous_robot = *best_ * (odom_from_robot * last_step_.Inverse());
  const Pose2 scaled_step{odometry_scale_ * last_step_.x, odometry_scale_ * last_step_.y, last_step_.theta};
  const Pose2 predicted = (previous_robot * scaled_step) * odom_from_robot.Inverse();
  const NewestMatch matched = MatchNewest(predicted, odom_from_robot, scan, field, grid);
  LearnOdometryScale(previous_robot, matched.map_from_odom * odom_from_robot, matched.information);
  best_ = matched.map_from_odom;
  double score = matched.score;
  Challenge(odom_from_robot, field, free_cells);
  if (challenger_ && challenger_streak_ >= options_.switch_confirmations) {
    // Overwhelming evidence, over many updates that moved with the odometry: a jump.
    const NewestMatch jumped = MatchNewest(*challenger_, odom_from_robot, scan, field, grid);
    best_ = jumped.map_from_odom;
    score = jumped.score;
    challenger_.reset();
    challenger_streak_ = 0;
  }
  poor_streak_ = score < options_.lost_score ? poor_streak_ + 1 : 0;
  const bool lost = poor_streak_ >= options_.lost_updates;
  if (lost) streak_ = 0;  // a kidnap: the search starts again from the last pose
  estimate_ = {*best_, score, !lost, false};
}

void Localiser::LearnOdometryScale(const Pose2& previous_robot, const Pose2& matched_robot,
                                   const Eigen::Matrix3d& information) {
  const Eigen::Vector2d step = last_step_.translation();  // robot frame
  const double length = step.norm();
  if (length < options_.scale_min_step_m || length > options_.sampled_step_m) return;
  // Only where the scan fixes the pose along the step: in a corridor the matched step is
  // the prediction's, and would only confirm the scale it was predicted with. The
  // information is the map frame's, so the step is turned into it.
  const Eigen::Vector2d along = (previous_robot * step - previous_robot.translation()) / length;
  const Eigen::Matrix2d xy = information.topLeftCorner<2, 2>();
  if (along.dot(xy * along) < options_.scale_min_share * xy.trace()) return;
  const Eigen::Vector2d matched = (previous_robot.Inverse() * matched_robot).translation();  // robot frame
  const double forget = std::exp(-length / options_.scale_memory_m);
  scale_moved_ = forget * scale_moved_ + matched.dot(step);
  scale_odometry_ = forget * scale_odometry_ + length * length;
  scale_path_m_ += length;
  if (scale_path_m_ < options_.scale_min_path_m) return;
  odometry_scale_ = std::clamp(scale_moved_ / scale_odometry_, 1.0 - options_.max_scale_error,
                               1.0 + options_.max_scale_error);
}

void Localiser::Challenge(const Pose2& odom_from_robot, const DistanceField& field,
                          const FreeCells& free_cells) {
  const std::vector<Eigen::Vector2d> points =
      DrawEndpoints(options_.tracking_window_path_m, options_.tracking_window_turn_rad);
  const double tracked = Score(*best_, points, field);
  std::optional<std::pair<Pose2, double>> challenger;
  if (challenger_) {
    challenger = Refine(*challenger_, options_.gaussian_sigma_m, options_.gaussian_sigma_rad, 0.0, odom_from_robot,
                        points, field);
  }
  // Only a draw scoring above the tracked pose by the margin is used: the others need not
  // be scored in full.
  if (auto drawn = DrawUniform(options_.uniform_when_localised, odom_from_robot, points, field, free_cells,
                               tracked + options_.switch_margin);
      drawn && drawn->second > tracked + options_.switch_margin && (!challenger || drawn->second > challenger->second)) {
    auto refined = Refine(drawn->first, options_.gaussian_sigma_m, options_.gaussian_sigma_rad, 0.0, odom_from_robot,
                          points, field);
    if (!challenger || refined.second > challenger->second) {
      // A new challenger starts its count again unless it is where the old one was.
      if (!challenger || Distinct(refined.first, challenger->first, odom_from_robot)) challenger_streak_ = 0;
      challenger = refined;
    }
  }
  if (!challenger || challenger->second <= tracked + options_.switch_margin ||
      !Distinct(challenger->first, *best_, odom_from_robot)) {
    challenger_.reset();
    challenger_streak_ = 0;
    return;
  }
  challenger_ = challenger->first;
  ++challenger_streak_;
}

}  // namespace semap
