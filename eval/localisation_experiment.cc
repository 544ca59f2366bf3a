#include "eval/localisation_experiment.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "eval/localisation_cases.h"

namespace semap::eval {
namespace {

enum class CaseKind { kWorld, kEmptyWorld, kDenseLog, kSparseLog };

struct Case {
  CaseKind kind = CaseKind::kWorld;
  std::string place;  // world name or log file
  std::string laser;  // worlds only
  std::string odometry;
  uint64_t seed = 1;
};

struct Score {
  int frames = 0, scored = 0, within = 0, placed = 0, localised = 0, wrong = 0;
  int first_localised = -1;
  double worst_m = 0.0;
  int long_first = 0, long_second = 0, frames_first = 0;
  std::vector<double> errors;  // of scored frames; infinity when not localised
  std::vector<PlacementTrace::Frame> frames_traced;  // with LocalisationOptions::frame_table
};

std::vector<Case> Cases(const LocalisationOptions& o) {
  std::vector<Case> cases;
  for (int k = 0; k < o.seeds; ++k) {
    const uint64_t seed = o.first_seed + static_cast<uint64_t>(k);
    for (const std::string& world : o.worlds) {
      for (const std::string& laser : o.lasers) {
        for (const std::string& odometry : o.odometry) cases.push_back({CaseKind::kWorld, world, laser, odometry, seed});
        cases.push_back({CaseKind::kEmptyWorld, world, laser, "default", seed});
      }
    }
    for (const std::string& log : o.dense_logs) cases.push_back({CaseKind::kDenseLog, log, "", "log", seed});
    for (const std::string& log : o.sparse_logs) cases.push_back({CaseKind::kSparseLog, log, "", "log", seed});
  }
  return cases;
}

Score ScoreTrace(const PlacementTrace& trace, const LocalisationOptions& o) {
  Score s;
  s.frames = static_cast<int>(trace.frames.size());
  s.long_first = trace.long_tracks_first;
  s.long_second = trace.long_tracks_second;
  for (int i = 0; i < s.frames; ++i) {
    const PlacementTrace::Frame& f = trace.frames[static_cast<std::size_t>(i)];
    if (f.localised) {
      ++s.localised;
      if (s.first_localised < 0) s.first_localised = i;
      s.worst_m = std::max(s.worst_m, f.error_m);
      s.wrong += f.error_m > o.wrong_m;
    }
    if (i < o.settle_frames) continue;
    ++s.scored;
    const bool within = f.localised && f.error_m <= o.tolerance_m && f.error_rad <= o.tolerance_rad;
    s.within += within;
    s.placed += f.localised && f.error_m <= o.placed_m;
    s.errors.push_back(f.localised ? f.error_m : std::numeric_limits<double>::infinity());
  }
  return s;
}

absl::StatusOr<Score> RunCase(const Case& c, const LocalisationOptions& o) {
  CaseOptions options;
  options.seed = c.seed;
  options.laser_rate_hz = o.laser_rate_hz;
  absl::StatusOr<SessionPair> sessions =
      c.kind == CaseKind::kWorld || c.kind == CaseKind::kEmptyWorld
          ? SimulatedSessions(c.place, c.laser, c.odometry, c.kind == CaseKind::kEmptyWorld, options)
          : LogSessions(o.data_dir + "/" + c.place, options);
  if (!sessions.ok()) return sessions.status();
  absl::StatusOr<PlacementTrace> trace = RunSessions(*sessions, options);
  if (!trace.ok()) {
    return absl::Status(trace.status().code(), absl::StrCat(c.place, " seed ", c.seed, ": ", trace.status().message()));
  }
  Score score = ScoreTrace(*trace, o);
  if (o.frame_table) score.frames_traced = std::move(trace->frames);
  score.frames_first = static_cast<int>(sessions->first.size());
  return score;
}

std::string Fixed(double v, int digits = 3) { return absl::StrFormat("%.*f", digits, v); }

std::string KindName(CaseKind kind) {
  switch (kind) {
    case CaseKind::kWorld: return "world";
    case CaseKind::kEmptyWorld: return "empty-world";
    case CaseKind::kDenseLog: return "dense-log";
    case CaseKind::kSparseLog: return "sparse-log";
  }
  return "?";
}

// The share that counts for a case: frames within tolerance, or placed for sparse logs.
double Headline(const Case& c, const Score& s) {
  return c.kind == CaseKind::kSparseLog ? Share(s.placed, s.scored) : Share(s.within, s.scored);
}

ExperimentOutput CaseTable(const std::vector<Case>& cases, const std::vector<Score>& scores) {
  ExperimentOutput out;
  out.name = "localisation";
  out.table.header = {"kind", "place", "laser", "odometry", "seed", "frames", "scored", "within_share",
                      "placed_share", "localised_share", "first_localised", "worst_error_m", "wrong_frames"};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const Score& s = scores[i];
    if (c.kind == CaseKind::kEmptyWorld) continue;
    out.table.rows.push_back({KindName(c.kind), c.place, c.laser, c.odometry, absl::StrCat(c.seed),
                              absl::StrCat(s.frames), absl::StrCat(s.scored), Fixed(Share(s.within, s.scored)),
                              Fixed(Share(s.placed, s.scored)), Fixed(Share(s.localised, s.frames)),
                              absl::StrCat(s.first_localised), Fixed(s.worst_m), absl::StrCat(s.wrong)});
  }
  return out;
}

// Min and mean over seeds of each world x laser x odometry model, and of each log.
ExperimentOutput SummaryTable(const std::vector<Case>& cases, const std::vector<Score>& scores,
                              std::map<std::string, double>& headline) {
  struct Group {
    CaseKind kind;
    std::vector<double> shares;
    double worst_m = 0.0;
    int wrong = 0, latest_first = -1, never = 0;
  };
  std::map<std::string, Group> groups;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    if (c.kind == CaseKind::kEmptyWorld) continue;
    Group& g = groups.try_emplace(absl::StrCat(KindName(c.kind), ",", c.place, ",", c.laser, ",", c.odometry),
                                  Group{c.kind, {}}).first->second;
    g.shares.push_back(Headline(c, scores[i]));
    g.worst_m = std::max(g.worst_m, scores[i].worst_m);
    g.wrong += scores[i].wrong;
    g.latest_first = std::max(g.latest_first, scores[i].first_localised);
    g.never += scores[i].first_localised < 0;
  }
  ExperimentOutput out;
  out.name = "localisation_summary";
  out.table.header = {"kind", "place", "laser", "odometry", "seeds", "min_share", "mean_share",
                      "latest_first_localised", "never_localised", "worst_error_m", "wrong_frames"};
  std::map<CaseKind, std::vector<double>> by_kind;
  int wrong_in_worlds = 0, wrong_in_logs = 0;
  for (const auto& [key, g] : groups) {
    const double min = *std::min_element(g.shares.begin(), g.shares.end());
    double sum = 0.0;
    for (double v : g.shares) sum += v;
    std::vector<std::string> row;
    for (absl::string_view part : absl::StrSplit(key, ',')) row.emplace_back(part);
    row.insert(row.end(), {absl::StrCat(g.shares.size()), Fixed(min), Fixed(sum / g.shares.size()),
                           absl::StrCat(g.latest_first), absl::StrCat(g.never), Fixed(g.worst_m), absl::StrCat(g.wrong)});
    out.table.rows.push_back(std::move(row));
    by_kind[g.kind].insert(by_kind[g.kind].end(), g.shares.begin(), g.shares.end());
    (g.kind == CaseKind::kWorld ? wrong_in_worlds : wrong_in_logs) += g.wrong;
  }
  auto record = [&](CaseKind kind, const std::string& name) {
    const std::vector<double>& v = by_kind[kind];
    if (v.empty()) return;
    double sum = 0.0;
    for (double x : v) sum += x;
    headline[name + "_min"] = *std::min_element(v.begin(), v.end());
    headline[name + "_mean"] = sum / v.size();
  };
  record(CaseKind::kWorld, "worlds_within");
  record(CaseKind::kDenseLog, "dense_logs_within");
  record(CaseKind::kSparseLog, "sparse_logs_placed");
  headline["worlds_wrong_frames"] = wrong_in_worlds;
  headline["logs_wrong_frames"] = wrong_in_logs;
  return out;
}

// Long tracks in sessions where nothing moved, per 1000 frames.
ExperimentOutput EmptyTable(const std::vector<Case>& cases, const std::vector<Score>& scores,
                            std::map<std::string, double>& headline) {
  ExperimentOutput out;
  out.name = "localisation_empty";
  out.table.header = {"world", "laser", "seed", "frames_first", "long_tracks_first", "frames_second",
                      "long_tracks_second", "long_tracks_per_1000_frames"};
  double worst = 0.0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const Score& s = scores[i];
    if (c.kind != CaseKind::kEmptyWorld) continue;
    const double per_1000 = 1000.0 * (s.long_first + s.long_second) / std::max(1, s.frames_first + s.frames);
    worst = std::max(worst, per_1000);
    out.table.rows.push_back({c.place, c.laser, absl::StrCat(c.seed), absl::StrCat(s.frames_first),
                              absl::StrCat(s.long_first), absl::StrCat(s.frames), absl::StrCat(s.long_second),
                              Fixed(per_1000, 2)});
  }
  headline["empty_long_tracks_per_1000_max"] = worst;
  return out;
}

// Every traced frame of every case: where it was, where it was placed.
ExperimentOutput FramesTable(const std::vector<Case>& cases, const std::vector<Score>& scores) {
  ExperimentOutput out;
  out.name = "localisation_frames";
  out.table.header = {"kind", "place", "laser", "odometry", "seed", "frame", "localised", "score", "truth_x",
                      "truth_y", "truth_theta", "placed_x", "placed_y", "placed_theta", "error_m", "error_rad"};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    for (std::size_t k = 0; k < scores[i].frames_traced.size(); ++k) {
      const PlacementTrace::Frame& f = scores[i].frames_traced[k];
      out.table.rows.push_back({KindName(c.kind), c.place, c.laser, c.odometry, absl::StrCat(c.seed),
                                absl::StrCat(k), f.localised ? "1" : "0", Fixed(f.score), Fixed(f.truth.x),
                                Fixed(f.truth.y), Fixed(f.truth.theta), Fixed(f.placed.x), Fixed(f.placed.y),
                                Fixed(f.placed.theta), Fixed(f.error_m), Fixed(f.error_rad, 4)});
    }
  }
  return out;
}

// The share of scored frames placed within x metres, per world and laser (every odometry
// model and seed pooled) and per log.
Curves ErrorCurves(const std::vector<Case>& cases, const std::vector<Score>& scores) {
  constexpr double kMaxErrorM = 0.5, kStepM = 0.01;
  std::map<std::string, std::vector<double>> pooled;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    if (c.kind == CaseKind::kEmptyWorld) continue;
    std::vector<double>& errors = pooled[c.laser.empty() ? c.place : absl::StrCat(c.place, " ", c.laser)];
    errors.insert(errors.end(), scores[i].errors.begin(), scores[i].errors.end());
  }
  Curves curves;
  curves.title = "second session: frames placed within x of the truth";
  curves.x_label = "error (m)";
  curves.y_label = "frames (%)";
  for (auto& [name, errors] : pooled) {
    std::sort(errors.begin(), errors.end());
    curves.names.push_back(name);
    std::vector<std::pair<double, double>> line;
    for (double x = 0.0; x <= kMaxErrorM + 1e-9; x += kStepM) {
      const auto within = std::upper_bound(errors.begin(), errors.end(), x) - errors.begin();
      line.emplace_back(x, errors.empty() ? 0.0 : static_cast<double>(within) / errors.size());
    }
    curves.lines.push_back(std::move(line));
  }
  return curves;
}

}  // namespace

absl::StatusOr<std::vector<ExperimentOutput>> RunLocalisationExperiment(
    const LocalisationOptions& options, const std::function<void(const std::string&)>& progress) {
  const std::vector<Case> cases = Cases(options);
  std::vector<Score> scores(cases.size());
  std::vector<absl::Status> failures(cases.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex report;
  auto work = [&] {
    for (std::size_t i = next++; i < cases.size(); i = next++) {
      absl::StatusOr<Score> score = RunCase(cases[i], options);
      if (score.ok()) {
        scores[i] = std::move(*score);
      } else {
        failures[i] = score.status();
      }
      const Case& c = cases[i];
      std::lock_guard<std::mutex> lock(report);
      progress(absl::StrCat(++done, "/", cases.size(), " ", KindName(c.kind), " ", c.place, " ", c.laser, " ",
                            c.odometry, " seed ", c.seed, ": ",
                            score.ok() ? absl::StrCat(Fixed(Headline(c, *score)), " within, worst ",
                                                      Fixed(score->worst_m), " m, long tracks ",
                                                      score->long_first, "+", score->long_second)
                                       : std::string(score.status().message())));
    }
  };
  std::vector<std::thread> workers;
  for (int k = 0; k < std::max(1, options.threads); ++k) workers.emplace_back(work);
  for (std::thread& w : workers) w.join();
  for (const absl::Status& f : failures) {
    if (!f.ok()) return f;
  }
  std::map<std::string, double> headline;
  std::vector<ExperimentOutput> outputs;
  outputs.push_back(CaseTable(cases, scores));
  outputs.back().curves.push_back(ErrorCurves(cases, scores));
  outputs.push_back(SummaryTable(cases, scores, headline));
  outputs.push_back(EmptyTable(cases, scores, headline));
  if (options.frame_table) outputs.push_back(FramesTable(cases, scores));
  headline["cases"] = static_cast<double>(cases.size());
  outputs.front().headline = headline;
  return outputs;
}

}  // namespace semap::eval
