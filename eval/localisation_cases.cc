#include "eval/localisation_cases.h"

#include <cmath>
#include <numbers>
#include <random>

#include "absl/strings/str_cat.h"
#include "core/pipeline/site_pipeline.h"
#include "robot-agent/replay/carmen_log.h"
#include "robot-agent/sim/scenario.h"

namespace semap::eval {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr char kSite[] = "localisation";
// How far off the second session's odometry origin may be from the map's: anywhere in a
// building, any heading.
constexpr double kUnknownStartRangeM = 50.0;
// Logs whose timestamps are broken get this spacing between frames instead.
constexpr double kFallbackFramePeriodS = 0.5;

// The drifting odometry of a log's second session.
sim::OdometryModel LogOdometryError() {
  sim::OdometryModel model;
  model.translation_noise = 0.01;
  model.rotation_noise = 0.01;
  model.rotation_per_metre = 0.0;
  model.scale_error = 0.03;
  model.heading_bias_per_metre = 2.0 * kDegree;
  return model;
}

SensorFrame FrameOf(const std::string& session, uint64_t sequence, double timestamp, const Pose2& odometry,
                    LaserScan scan) {
  SensorFrame frame;
  frame.site_id = kSite;
  frame.robot_id = "eval";
  frame.session_id = session;
  frame.sequence = sequence;
  frame.timestamp = timestamp;
  frame.odometry = odometry;
  frame.scan = std::move(scan);
  return frame;
}

// True when every timestamp is after the one before: otherwise the log's clock is broken.
bool Increasing(const std::vector<replay::LogScan>& scans) {
  for (std::size_t i = 1; i < scans.size(); ++i) {
    if (!(scans[i].timestamp > scans[i - 1].timestamp)) return false;
  }
  return true;
}

}  // namespace

Pose2 UnknownStart(uint64_t seed) {
  std::mt19937_64 rng(seed * 0x2545F4914F6CDD1Dull + 7);
  std::uniform_real_distribution<double> place(-kUnknownStartRangeM, kUnknownStartRangeM);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  return {place(rng), place(rng), heading(rng)};
}

absl::StatusOr<SessionPair> SimulatedSessions(const std::string& world, const std::string& laser,
                                              const std::string& odometry, bool empty, const CaseOptions& options) {
  absl::StatusOr<sim::LaserModel> laser_model = sim::LaserByName(laser);
  if (!laser_model.ok()) return laser_model.status();
  absl::StatusOr<sim::OdometryModel> odometry_model = sim::OdometryByName(odometry);
  if (!odometry_model.ok()) return odometry_model.status();
  sim::ScenarioOptions scenario;
  scenario.world = world;
  scenario.kind = sim::ScenarioKind::kDays;
  scenario.runs = 2;
  scenario.seed = options.seed;
  scenario.laser_rate_hz = options.laser_rate_hz;
  scenario.laser = *laser_model;
  scenario.person = !empty;
  scenario.objects = !empty;
  scenario.site_id = kSite;
  SessionPair pair;
  // The map-defining run with exact odometry, as from a SLAM: the map frame is the dock's.
  scenario.odometry = *sim::OdometryByName("exact");
  absl::StatusOr<std::unique_ptr<sim::ScenarioRunner>> first = sim::ScenarioRunner::Create(scenario);
  if (!first.ok()) return first.status();
  while (std::optional<sim::SimFrame> f = (*first)->Next()) {
    if (f->truth.run != 0) break;
    pair.first.push_back({std::move(f->frame), f->truth.robot_pose});
  }
  scenario.odometry = *odometry_model;
  absl::StatusOr<std::unique_ptr<sim::ScenarioRunner>> second = sim::ScenarioRunner::Create(scenario);
  if (!second.ok()) return second.status();
  (*second)->SkipToRun(1);
  const Pose2 offset = UnknownStart(options.seed);
  while (std::optional<sim::SimFrame> f = (*second)->Next()) {
    f->frame.odometry = offset * f->frame.odometry;
    pair.second.push_back({std::move(f->frame), f->truth.robot_pose});
  }
  return pair;
}

absl::StatusOr<SessionPair> LogSessions(const std::string& path, const CaseOptions& options) {
  absl::StatusOr<replay::CarmenLog> log = replay::ReadCarmenLog(path);
  if (!log.ok()) return log.status();
  if (log->scans.size() < 4) return absl::InvalidArgumentError(absl::StrCat(path, ": too few scans to split"));
  const bool clock = Increasing(log->scans);
  const double t0 = log->scans.front().timestamp;
  auto time_of = [&](std::size_t i) { return clock ? log->scans[i].timestamp - t0 : kFallbackFramePeriodS * i; };
  SessionPair pair;
  const Pose2 offset = UnknownStart(options.seed);
  sim::Odometry odometry(LogOdometryError(), offset * log->scans[1].robot_pose, options.seed ^ 0x9E3779B9ull);
  for (std::size_t i = 0; i < log->scans.size(); ++i) {
    const replay::LogScan& s = log->scans[i];
    if (i % 2 == 0) {
      pair.first.push_back({FrameOf("even", pair.first.size() + 1, time_of(i), s.robot_pose, s.scan), s.robot_pose});
      continue;
    }
    const Pose2 odom = i == 1 ? odometry.pose() : odometry.Step(log->scans[i - 2].robot_pose, s.robot_pose);
    pair.second.push_back({FrameOf("odd", pair.second.size() + 1, time_of(i), odom, s.scan), s.robot_pose});
  }
  return pair;
}

absl::StatusOr<PlacementTrace> RunSessions(const SessionPair& sessions, const CaseOptions& options) {
  SitePipeline pipeline(kSite, SitePipeline::Options{});
  PlacementTrace trace;
  auto count_long = [&](const std::vector<Track>& ended, int& count) {
    for (const Track& t : ended) count += t.views.size() >= options.long_track_views;
  };
  for (const TruthFrame& f : sessions.first) {
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f.frame, f.frame.timestamp);
    if (!result.ok()) return result.status();
    count_long(result->tracks_ended, trace.long_tracks_first);
  }
  if (!sessions.first.empty()) {
    count_long(pipeline.EndSessionTracks(sessions.first.front().frame.session_id, 0.0).tracks_ended,
               trace.long_tracks_first);
  }
  for (const TruthFrame& f : sessions.second) {
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f.frame, f.frame.timestamp);
    if (!result.ok()) return result.status();
    PlacementTrace::Frame placed;
    placed.truth = f.truth;
    placed.placed = result->map_from_robot;
    placed.score = result->confidence;
    if (result->placement == Placement::kLocalised) {
      placed.localised = true;
      placed.error_m = (result->map_from_robot.translation() - f.truth.translation()).norm();
      placed.error_rad = std::abs(NormaliseAngle(result->map_from_robot.theta - f.truth.theta));
    }
    count_long(result->tracks_ended, trace.long_tracks_second);
    trace.frames.push_back(placed);
  }
  if (!sessions.second.empty()) {
    count_long(pipeline.EndSessionTracks(sessions.second.front().frame.session_id, 0.0).tracks_ended,
               trace.long_tracks_second);
  }
  return trace;
}

}  // namespace semap::eval
