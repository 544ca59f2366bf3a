#ifndef SEMAP_ROBOT_AGENT_SIM_SCENARIO_H_
#define SEMAP_ROBOT_AGENT_SIM_SCENARIO_H_

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/sensors/sensor_frame.h"
#include "robot-agent/sim/sensors.h"
#include "robot-agent/sim/trajectory.h"
#include "robot-agent/sim/world.h"

namespace semap::sim {

enum class ScenarioKind {
  kExploration,  // (a) one tour through the world
  kDays,         // (b) repeated tours; objects moved, added, removed between runs (thesis 3.5.2)
  kApproach,     // (c) approach-and-circle from six directions around one object (thesis 5.4.1)
  kSpiral,       // (d) spirals around one object (thesis 4.4)
};
absl::StatusOr<ScenarioKind> ParseScenarioKind(const std::string& name);
std::string ScenarioKindName(ScenarioKind kind);

struct ScenarioOptions {
  std::string world = "house";  // bundled name or path (approach and spiral default to lab)
  ScenarioKind kind = ScenarioKind::kExploration;
  uint64_t seed = 1;
  int runs = 0;             // 0: the kind's default (1, 8, 6 per object, 2 per object)
  int moved_per_run = 8;    // days: objects moved between two runs (thesis 3.5.2: 8)
  int added_per_run = 1;    // days: objects brought in between runs
  int removed_per_run = 1;  // days: objects taken away between runs
  bool person = true;       // a person walks the world's person_path (exploration, days)
  // false: the world's movable objects stay out and none is brought in, so that nothing
  // but the person (if any) is not structure: an empty building (exploration, days).
  bool objects = true;
  // Exploration and days: this many small things (the catalogue's small types in turn:
  // mugs, a bottle, a book) on the world's tables and desks, above the laser's plane;
  // each day after the first moves this many of them to other spots on tops.
  int small_things = 0;
  int small_moved_per_run = 2;
  // approach and spiral: the objects recorded, each alone on the stage; empty = every
  // movable type but the person.
  std::vector<std::string> object_types;
  double laser_rate_hz = 40.0;
  double rgbd_rate_hz = 0.0;  // 0: no camera frames
  // From this run on the robot has no laser, only its camera (frames without a scan);
  // -1: it always has one. A camera-only robot needs poses of its own (own_localiser).
  int camera_only_from_run = -1;
  // The robot's own localiser (AMCL on a map of the site, say): each frame carries its
  // pose in the map frame (the dock's), the true pose with independent gaussian errors
  // of these deviations, which it also sends as the pose's sigmas.
  struct OwnLocaliser {
    double sigma_m = 0.02;
    double sigma_rad = 0.01;
  };
  std::optional<OwnLocaliser> own_localiser;
  MotionLimits motion;
  LaserModel laser;
  CameraModel camera;
  OdometryModel odometry;
  std::string site_id = "sim";
  std::string robot_id = "sim-robot";
};

// What really happened at one frame; never sent to the server.
struct ObjectTruth {
  int32_t id = 0;
  std::string type;
  Pose2 pose;
  double elevation_m = 0.0;  // the top it stands on; 0: the floor
};
struct FrameTruth {
  int run = 0;
  Pose2 robot_pose;                 // map (= dock) frame
  std::vector<int32_t> beam_ids;    // per beam
  std::vector<int32_t> pixel_ids;   // per pixel, when the frame has an image
  std::vector<ObjectTruth> objects; // every object, the person included, at this instant
};

struct SimFrame {
  SensorFrame frame;
  FrameTruth truth;
};

// One run: a session of its own, with the objects where they stand during it.
struct RunPlan {
  std::string session_id;
  std::vector<TimedPose> trajectory;  // true poses, world frame
  std::vector<Placed> objects;
  bool person = false;
  double person_phase_s = 0.0;  // where along its walk the person is at the run's start
  double illumination = 1.0;
  std::string subject;          // approach and spiral: the recorded object's type
};

// Generates a scenario's frames one at a time (a days scenario is tens of thousands of
// frames; they are never all held). The same options give the same frames, bit for bit.
class ScenarioRunner {
 public:
  static absl::StatusOr<std::unique_ptr<ScenarioRunner>> Create(const ScenarioOptions& options);

  const ScenarioOptions& options() const { return options_; }
  const World& world() const { return world_; }
  const std::vector<RunPlan>& runs() const { return runs_; }
  std::size_t total_frames() const;

  // The next frame, or nothing when the scenario is over.
  std::optional<SimFrame> Next();
  // Goes on from the start of run `run` (0-based); the runs before it are never made. A
  // run's frames depend only on the options and its index, so they are the same either way.
  void SkipToRun(std::size_t run);

  // Looking again after run `run`'s tour (the robot drives the routes SuggestLooks gave):
  // from where the tour ended through `points` (map frame), with the objects where they
  // stood in the run and the person walking on. It goes on with the run's session, as a
  // robot that streams as it goes: sequence numbers, the clock and the odometry (its
  // drift too) continue from the tour's last frame, so the server goes on from where it
  // placed the robot. Its frames come from NextLook() until it returns nothing; their
  // truth names the run. Returns how many frames it will make; INVALID_ARGUMENT for a run
  // whose tour has not been made yet, no points, or a point that is not finite. Next() is
  // not disturbed.
  absl::StatusOr<std::size_t> StartLooks(std::size_t run, const std::vector<Eigen::Vector2d>& points);
  std::optional<SimFrame> NextLook();
  // Where run's tour ends (map frame), and how far it goes (metres).
  Pose2 TourEnd(std::size_t run) const;
  double TourLength(std::size_t run) const;

 private:
  // What a stretch of driving needs to make its frames: the run it belongs to, and its
  // own world, noise, odometry and camera clock.
  struct Drive {
    std::size_t run = 0;
    RunPlan plan;
    World world;
    std::mt19937_64 rng;
    std::unique_ptr<Odometry> odometry;
    double next_rgbd_time = 0.0;
    // A look goes on with its run's session: its frames' sequence numbers and clock
    // follow the tour's.
    uint64_t sequence_offset = 0;
    double time_offset_s = 0.0;
    std::size_t step = 0;
  };
  SimFrame MakeFrame(Drive& drive);

  ScenarioRunner(const ScenarioOptions& options, World world) : options_(options), world_(std::move(world)) {}
  void PlanRuns();
  void StartRun(std::size_t run);

  const ScenarioOptions options_;
  World world_;
  std::vector<RunPlan> runs_;
  std::size_t run_ = 0;
  bool run_started_ = false;
  Drive tour_;
  std::optional<Drive> looks_;
  // What each made tour's odometry said at its last frame, for its looks to go on from.
  std::map<std::size_t, Pose2> tour_end_odometry_;
};

}  // namespace semap::sim

#endif  // SEMAP_ROBOT_AGENT_SIM_SCENARIO_H_
