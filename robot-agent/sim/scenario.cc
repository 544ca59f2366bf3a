#include "robot-agent/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "absl/strings/str_cat.h"

namespace semap::sim {
namespace {

constexpr int32_t kPersonId = 1000;  // the walking person's ground-truth id
constexpr double kPersonSpeed = 0.8;

// Per-run seeds, so that a run's frames depend only on the seed and its index.
uint64_t RunSeed(uint64_t seed, std::size_t run) { return seed * 0x9E3779B97F4A7C15ull + run * 0xBF58476D1CE4E5B9ull + 1; }

}  // namespace

absl::StatusOr<ScenarioKind> ParseScenarioKind(const std::string& name) {
  if (name == "exploration") return ScenarioKind::kExploration;
  if (name == "days") return ScenarioKind::kDays;
  if (name == "approach") return ScenarioKind::kApproach;
  if (name == "spiral") return ScenarioKind::kSpiral;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown scenario '", name, "'; use exploration, days, approach or spiral"));
}

std::string ScenarioKindName(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kExploration: return "exploration";
    case ScenarioKind::kDays: return "days";
    case ScenarioKind::kApproach: return "approach";
    case ScenarioKind::kSpiral: return "spiral";
  }
  return "?";
}

absl::StatusOr<std::unique_ptr<ScenarioRunner>> ScenarioRunner::Create(const ScenarioOptions& options) {
  if (options.laser_rate_hz <= 0 || options.laser_rate_hz > 1000) {
    return absl::InvalidArgumentError(absl::StrCat("laser rate ", options.laser_rate_hz, " Hz; it must be in (0, 1000]"));
  }
  if (options.runs < 0 || options.runs > 10000) {
    return absl::InvalidArgumentError(absl::StrCat("runs is ", options.runs, "; it must be 0 to 10000"));
  }
  for (const std::string& type : options.object_types) {
    absl::StatusOr<const ObjectType*> found = FindType(type);
    if (!found.ok()) return found.status();
    if (!(*found)->movable) return absl::InvalidArgumentError(absl::StrCat("'", type, "' is static furniture"));
  }
  absl::StatusOr<World> world = LoadWorld(options.world);
  if (!world.ok()) return world.status();
  const bool needs_tour = options.kind == ScenarioKind::kExploration || options.kind == ScenarioKind::kDays;
  if (needs_tour && world->tour.empty()) {
    return absl::FailedPreconditionError(absl::StrCat("world '", world->name, "' has no tour for this scenario"));
  }
  std::unique_ptr<ScenarioRunner> runner(new ScenarioRunner(options, std::move(*world)));
  runner->PlanRuns();
  return runner;
}

namespace {

using Rng = std::mt19937_64;

double Unit(Rng& rng) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng); }

double RandomHeading(Rng& rng) { return NormaliseAngle(2 * std::numbers::pi * Unit(rng)); }

RobotMapPose OwnLocaliserPose(const Pose2& truth, const ScenarioOptions::OwnLocaliser& localiser, Rng& rng) {
  std::normal_distribution<double> metres(0.0, localiser.sigma_m), radians(0.0, localiser.sigma_rad);
  const double dx = metres(rng), dy = metres(rng), dtheta = radians(rng);
  return {{truth.x + dx, truth.y + dy, NormaliseAngle(truth.theta + dtheta)}, localiser.sigma_m, localiser.sigma_rad};
}

// A day's changes (thesis 3.5.2). Takes some things away, freeing their spots.
void RemoveSome(int count, std::vector<Placed>& objects, std::vector<Pose2>& free_spots, Rng& rng) {
  for (int k = 0; k < count && objects.size() > 1; ++k) {
    const std::size_t victim = static_cast<std::size_t>(Unit(rng) * objects.size()) % objects.size();
    free_spots.push_back(objects[victim].pose);
    objects.erase(objects.begin() + static_cast<long>(victim));
  }
}

// Moves some: they and the free spots are shuffled together, and each lands turned anyhow.
void MoveSome(int count, std::vector<Placed>& objects, std::vector<Pose2>& free_spots, Rng& rng) {
  std::vector<std::size_t> order(objects.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  const std::size_t moved = std::min<std::size_t>(count, objects.size());
  std::vector<Pose2> spots = free_spots;
  for (std::size_t k = 0; k < moved; ++k) spots.push_back(objects[order[k]].pose);
  std::shuffle(spots.begin(), spots.end(), rng);
  for (std::size_t k = 0; k < moved; ++k) {
    Pose2 spot = spots[k];
    spot.theta = RandomHeading(rng);
    objects[order[k]].pose = spot;
  }
  free_spots.assign(spots.begin() + static_cast<long>(moved), spots.end());
}

// Brings things of random movable types (never a second person) onto free spots, each
// under an id no earlier run used.
void AddSome(int count, const std::vector<RunPlan>& planned, std::vector<Placed>& objects,
             std::vector<Pose2>& free_spots, Rng& rng) {
  const std::vector<std::string> movable = MovableTypeNames();
  for (int k = 0; k < count && !free_spots.empty(); ++k) {
    std::string type;
    do {
      type = movable[static_cast<std::size_t>(Unit(rng) * movable.size()) % movable.size()];
    } while (type == "person");
    int32_t id = 1;
    for (const Placed& o : objects) id = std::max(id, o.id + 1);
    for (const RunPlan& plan : planned) {
      for (const Placed& o : plan.objects) id = std::max(id, o.id + 1);
    }
    Pose2 spot = free_spots.back();
    free_spots.pop_back();
    spot.theta = RandomHeading(rng);
    objects.push_back({id, *FindType(type), spot});
  }
}

// Small things, each on its own spot of the world's tops, numbered after `objects`. They
// draw from a random stream of their own, so that a scenario without them is unchanged.
std::vector<Placed> PlaceSmallThings(int count, const std::vector<Placed>& objects, std::vector<SurfaceSpot>& spots,
                                     Rng& rng) {
  std::shuffle(spots.begin(), spots.end(), rng);
  const std::vector<std::string> types = SmallTypeNames();
  int32_t id = 1;
  for (const Placed& o : objects) id = std::max(id, o.id + 1);
  std::vector<Placed> small;
  for (int k = 0; k < count && !spots.empty() && !types.empty(); ++k) {
    const SurfaceSpot spot = spots.back();
    spots.pop_back();
    const ObjectType* type = *FindType(types[static_cast<std::size_t>(k) % types.size()]);
    small.push_back({id++, type, {spot.pose.x, spot.pose.y, RandomHeading(rng)}, spot.elevation_m});
  }
  return small;
}

// Moves some small things to free spots on tops (their old spots become free).
void MoveSmallThings(int count, std::vector<Placed>& small, std::vector<SurfaceSpot>& spots, Rng& rng) {
  std::shuffle(spots.begin(), spots.end(), rng);
  for (int k = 0; k < count && !spots.empty() && !small.empty(); ++k) {
    Placed& thing = small[static_cast<std::size_t>(Unit(rng) * small.size()) % small.size()];
    const SurfaceSpot to = spots.back();
    spots.back() = {thing.pose, thing.elevation_m};
    thing.pose = {to.pose.x, to.pose.y, RandomHeading(rng)};
    thing.elevation_m = to.elevation_m;
    std::shuffle(spots.begin(), spots.end(), rng);
  }
}

// The spacing of small things' spots on tops: a mug and a bottle 30 cm apart are two
// things to the camera.
constexpr double kSurfaceSpotSpacingM = 0.3;
// The small things' random stream, beside the scenario's seed.
constexpr uint64_t kSmallThingsStream = 29;

// Exploration and days: the world's tour, run after run, the things changed between runs
// in the days scenario.
std::vector<RunPlan> PlanTours(const ScenarioOptions& options, const World& world, const MotionLimits& motion,
                               const std::string& prefix, Rng& rng) {
  const bool days = options.kind == ScenarioKind::kDays;
  const int runs = options.runs > 0 ? options.runs : (days ? 8 : 1);
  std::vector<Placed> objects = options.objects ? world.objects : std::vector<Placed>{};
  std::vector<Pose2> free_spots = world.placements;
  std::seed_seq small_seed{options.seed, kSmallThingsStream};
  Rng small_rng(small_seed);
  std::vector<SurfaceSpot> tops = SurfaceSpots(world, kSurfaceSpotSpacingM);
  std::vector<Placed> small = PlaceSmallThings(options.small_things, objects, tops, small_rng);
  std::vector<RunPlan> plans;
  for (int r = 0; r < runs; ++r) {
    if (r > 0 && days) {
      RemoveSome(options.removed_per_run, objects, free_spots, rng);
      MoveSome(options.moved_per_run, objects, free_spots, rng);
      if (options.objects) AddSome(options.added_per_run, plans, objects, free_spots, rng);
      MoveSmallThings(options.small_moved_per_run, small, tops, small_rng);
    }
    RunPlan plan;
    plan.session_id = absl::StrCat(prefix, "-run", r + 1);
    plan.trajectory = FollowWaypoints(world.dock, world.tour, motion);
    plan.objects = objects;
    plan.objects.insert(plan.objects.end(), small.begin(), small.end());
    plan.person = options.person && world.person_path.size() >= 2;
    plan.person_phase_s = 30.0 * Unit(rng);
    plan.illumination = 0.8 + 0.4 * Unit(rng);
    plans.push_back(std::move(plan));
  }
  return plans;
}

// Approach and spiral: each subject alone on the stage, run after run from around it.
std::vector<RunPlan> PlanStagedRuns(const ScenarioOptions& options, const World& world, const MotionLimits& motion,
                                    const std::string& prefix, Rng& rng) {
  std::vector<std::string> subjects = options.object_types;
  if (subjects.empty()) {
    for (const std::string& t : MovableTypeNames()) {
      if (t != "person") subjects.push_back(t);
    }
  }
  const bool approach = options.kind == ScenarioKind::kApproach;
  const int per_object = options.runs > 0 ? options.runs : (approach ? 6 : 2);
  std::vector<RunPlan> plans;
  for (const std::string& subject : subjects) {
    for (int r = 0; r < per_object; ++r) {
      RunPlan plan;
      plan.session_id = absl::StrCat(prefix, "-", subject, "-", r + 1);
      plan.subject = subject;
      const double jitter = (Unit(rng) - 0.5) * 0.3;
      if (approach) {
        // Six directions, 60 degrees apart; then round the object, either way.
        const double bearing = 2 * std::numbers::pi * r / per_object + jitter;
        const double arc = (Unit(rng) < 0.5 ? 1.0 : -1.0) * (std::numbers::pi / 2 + Unit(rng) * std::numbers::pi / 2);
        plan.trajectory = ApproachAndCircle(world.stage, bearing, 3.0, 1.0, arc, motion);
      } else {
        plan.trajectory = Spiral(world.stage, 2.5, 0.7, 2.0, 2 * std::numbers::pi * Unit(rng), r % 2 == 0, motion);
      }
      plan.objects = {{1, *FindType(subject), {world.stage.x(), world.stage.y(), RandomHeading(rng)}}};
      plan.illumination = 0.8 + 0.4 * Unit(rng);
      plans.push_back(std::move(plan));
    }
  }
  return plans;
}

}  // namespace

void ScenarioRunner::PlanRuns() {
  MotionLimits motion = options_.motion;
  motion.rate_hz = options_.laser_rate_hz;
  Rng rng(RunSeed(options_.seed, 999983));
  const std::string prefix = absl::StrCat(world_.name, "-", ScenarioKindName(options_.kind), "-s", options_.seed);
  const bool tours = options_.kind == ScenarioKind::kExploration || options_.kind == ScenarioKind::kDays;
  runs_ = tours ? PlanTours(options_, world_, motion, prefix, rng) : PlanStagedRuns(options_, world_, motion, prefix, rng);
}

std::size_t ScenarioRunner::total_frames() const {
  std::size_t total = 0;
  for (const RunPlan& plan : runs_) total += plan.trajectory.size();
  return total;
}

void ScenarioRunner::StartRun(std::size_t run) {
  const RunPlan& plan = runs_[run];
  tour_ = Drive{};
  tour_.run = run;
  tour_.plan = plan;
  tour_.world = world_;
  tour_.world.objects = plan.objects;
  tour_.rng.seed(RunSeed(options_.seed, run));
  // Every session's odometry frame is the dock's: the robot starts where it knows it is.
  const Pose2 start = world_.dock.Inverse() * plan.trajectory.front().pose;
  tour_.odometry = std::make_unique<Odometry>(options_.odometry, start, RunSeed(options_.seed, run) ^ 0x5bd1e995);
  run_started_ = true;
}

void ScenarioRunner::SkipToRun(std::size_t run) {
  run_ = run;
  run_started_ = false;
}

std::optional<SimFrame> ScenarioRunner::Next() {
  while (run_ < runs_.size() && run_started_ && tour_.step >= tour_.plan.trajectory.size()) {
    ++run_;
    run_started_ = false;
  }
  if (run_ >= runs_.size()) return std::nullopt;
  if (!run_started_) StartRun(run_);
  return MakeFrame(tour_);
}

Pose2 ScenarioRunner::TourEnd(std::size_t run) const {
  return world_.dock.Inverse() * runs_.at(run).trajectory.back().pose;
}

double ScenarioRunner::TourLength(std::size_t run) const {
  const std::vector<TimedPose>& t = runs_.at(run).trajectory;
  double length = 0;
  for (std::size_t i = 1; i < t.size(); ++i) length += (t[i].pose.translation() - t[i - 1].pose.translation()).norm();
  return length;
}

absl::StatusOr<std::size_t> ScenarioRunner::StartLooks(std::size_t run, const std::vector<Eigen::Vector2d>& points) {
  const auto odometry_end = tour_end_odometry_.find(run);
  if (odometry_end == tour_end_odometry_.end()) {
    return absl::InvalidArgumentError(absl::StrCat("run ", run, "'s tour has not been driven"));
  }
  if (points.empty()) return absl::InvalidArgumentError("a look needs at least one point to drive to");
  std::vector<Eigen::Vector2d> waypoints;
  for (const Eigen::Vector2d& p : points) {
    if (!p.allFinite()) return absl::InvalidArgumentError("a look's points must be finite");
    waypoints.push_back(world_.dock * p);
  }
  const RunPlan& plan = runs_[run];
  MotionLimits motion = options_.motion;
  motion.rate_hz = options_.laser_rate_hz;
  Drive drive;
  drive.run = run;
  drive.plan = plan;
  drive.plan.trajectory = FollowWaypoints(plan.trajectory.back().pose, waypoints, motion);
  drive.world = world_;
  drive.world.objects = plan.objects;
  drive.sequence_offset = plan.trajectory.size();
  drive.time_offset_s = plan.trajectory.back().time + 1.0 / options_.laser_rate_hz;
  const uint64_t seed = RunSeed(options_.seed, run) ^ 0x10c4a9a1u;  // noise of its own, reproducible
  drive.rng.seed(seed);
  drive.odometry = std::make_unique<Odometry>(options_.odometry, odometry_end->second, seed ^ 0x5bd1e995);
  const std::size_t frames = drive.plan.trajectory.size();
  looks_ = std::move(drive);
  return frames;
}

std::optional<SimFrame> ScenarioRunner::NextLook() {
  if (!looks_ || looks_->step >= looks_->plan.trajectory.size()) {
    looks_.reset();
    return std::nullopt;
  }
  return MakeFrame(*looks_);
}

SimFrame ScenarioRunner::MakeFrame(Drive& drive) {
  const RunPlan& plan = drive.plan;
  const std::size_t step = drive.step;
  const TimedPose& now = plan.trajectory[step];
  const double time = drive.time_offset_s + now.time;
  // Poses are in the world frame; the map frame is the dock's.
  const Pose2 map_from_world = world_.dock.Inverse();

  SimFrame sim;
  sim.truth.run = static_cast<int>(drive.run);
  sim.truth.robot_pose = map_from_world * now.pose;
  std::vector<SceneItem> extra;
  if (plan.person) {
    const Pose2 walker =
        WalkerPose(world_.person_path, kPersonSpeed, plan.person_phase_s + time);
    const ObjectType& person = **FindType("person");
    extra.push_back({kPersonId, walker, ShapeAt(person, time), person.Reach()});
    sim.truth.objects.push_back({kPersonId, "person", map_from_world * walker});
  }
  for (const Placed& o : drive.world.objects) {
    sim.truth.objects.push_back({o.id, o.type->name, map_from_world * o.pose, o.elevation_m});
  }
  const Scene scene(drive.world, time, extra);

  SensorFrame& frame = sim.frame;
  frame.site_id = options_.site_id;
  frame.robot_id = options_.robot_id;
  frame.session_id = plan.session_id;
  frame.sequence = drive.sequence_offset + step + 1;
  frame.timestamp = time;
  frame.odometry = step == 0 ? drive.odometry->pose()
                             : drive.odometry->Step(plan.trajectory[step - 1].pose, now.pose);
  const bool has_laser = options_.camera_only_from_run < 0 || sim.truth.run < options_.camera_only_from_run;
  if (has_laser) frame.scan = SimulateLaser(scene, now.pose, options_.laser, drive.rng, &sim.truth.beam_ids);
  if (options_.own_localiser) frame.map_pose = OwnLocaliserPose(sim.truth.robot_pose, *options_.own_localiser, drive.rng);
  if (options_.rgbd_rate_hz > 0 && now.time + 1e-9 >= drive.next_rgbd_time) {  // the drive's own camera clock
    frame.rgbd = SimulateCamera(scene, now.pose, options_.camera, plan.illumination, drive.rng, &sim.truth.pixel_ids);
    drive.next_rgbd_time += 1.0 / options_.rgbd_rate_hz;
  }
  ++drive.step;
  if (&drive == &tour_ && drive.step == plan.trajectory.size()) tour_end_odometry_[drive.run] = frame.odometry;
  return sim;
}

}  // namespace semap::sim
