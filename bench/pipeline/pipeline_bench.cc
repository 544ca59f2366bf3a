// The whole per-frame cost of a site's pipeline (SitePipeline::ProcessFrame: checks,
// localisation, detection, tracking, description, learning, the object memory, the map),
// for the session that defines a map and for a second session localised in it, on the
// simulated house and office (1081-beam Hokuyo, default odometry noise, an unknown start)
// and on two real logs, even scans mapping and odd scans localised: Freiburg 079 (360
// beams, a scan every 9 cm: the densest log we have) and the Intel lab (180 beams, a
// keyframe-rate log: nearly every step is long enough to be searched by sampling).
// Each iteration streams a whole session; `us_per_frame` is the wall time per frame and
// `<stage>_us` each stage's share of it (SitePipeline::stage_times), so one run is also
// the profile. Run with --benchmark_repetitions=5 for min and median. The thesis's cycle was 72.4 ms a frame (3.5.2); our goal is 1 ms.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "core/pipeline/site_pipeline.h"
#include "core/pipeline/stage_times.h"
#include "eval/localisation_cases.h"

namespace semap {
namespace {

enum class Case { kHouse, kOffice, kFreiburg079Log, kIntelLog };

const char* CaseName(Case c) {
  switch (c) {
    case Case::kHouse: return "house";
    case Case::kOffice: return "office";
    case Case::kFreiburg079Log: return "freiburg-079";
    case Case::kIntelLog: return "intel";
  }
  return "";
}

// A case that cannot be set up, or a frame the pipeline refuses, makes every figure
// meaningless: say why and stop.
void CheckOk(const absl::Status& status) {
  if (status.ok()) return;
  std::fprintf(stderr, "pipeline_bench: %s\n", status.ToString().c_str());
  std::exit(1);
}

eval::SessionPair MakeSessions(Case c) {
  const eval::CaseOptions options;
  const bool log = c == Case::kFreiburg079Log || c == Case::kIntelLog;
  absl::StatusOr<eval::SessionPair> sessions =
      log ? eval::LogSessions(std::string(SEMAP_DATA_DIR) + "/" + CaseName(c) + "-corrected.log.gz", options)
          : eval::SimulatedSessions(CaseName(c), "hokuyo", "default", false, options);
  CheckOk(sessions.status());
  return *std::move(sessions);
}

// Each case's sessions, simulated or read when a benchmark first needs them.
const eval::SessionPair& Sessions(Case c) {
  static auto* const cases = new std::map<Case, eval::SessionPair>();
  auto it = cases->find(c);
  if (it == cases->end()) it = cases->emplace(c, MakeSessions(c)).first;
  return it->second;
}

// Stage times summed over frames, and the frames.
struct Accumulated {
  StageTimes times;
  void Add(const StageTimes& before, const StageTimes& after) {
    for (std::size_t s = 0; s < kPipelineStageCount; ++s) times.seconds[s] += after.seconds[s] - before.seconds[s];
    ++times.frames;
  }
};

// Streams a session's frames, each frame's stage times added to `placed` when the
// pipeline placed it (the defining session's frames always are) and to `searching`
// otherwise (the localiser still searching: a cost paid once per session).
void Stream(SitePipeline& pipeline, const std::vector<eval::TruthFrame>& frames, Accumulated& placed,
            Accumulated& searching) {
  for (const eval::TruthFrame& f : frames) {
    const StageTimes before = pipeline.stage_times();
    absl::StatusOr<FrameResult> result = pipeline.ProcessFrame(f.frame, f.frame.timestamp);
    CheckOk(result.status());
    (result->placement == Placement::kNotLocalised ? searching : placed).Add(before, pipeline.stage_times());
  }
}

void ReportStages(benchmark::State& state, const StageTimes& times) {
  const double frames = static_cast<double>(times.frames);
  if (frames == 0) return;
  for (std::size_t s = 0; s < kPipelineStageCount; ++s) {
    const auto stage = static_cast<PipelineStage>(s);
    state.counters[std::string(StageName(stage)) + "_us"] = times[stage] * 1e6 / frames;
  }
  state.counters["us_per_frame"] = times.Total() * 1e6 / frames;
  state.counters["frames"] = frames;
}

// Each iteration makes a fresh pipeline and streams one session on it, timed: the first
// (the map's), or with `localised` the second, after the first was streamed untimed.
void StreamOnFreshPipelines(benchmark::State& state, const eval::SessionPair& sessions, bool localised,
                            Accumulated& placed, Accumulated& searching) {
  state.SetLabel(CaseName(static_cast<Case>(state.range(0))));
  for (auto _ : state) {
    state.PauseTiming();
    auto pipeline = std::make_unique<SitePipeline>(sessions.first.front().frame.site_id, SitePipeline::Options{});
    if (localised) {
      Accumulated ignored;
      Stream(*pipeline, sessions.first, ignored, ignored);
      pipeline->EndSessionTracks(sessions.first.front().frame.session_id, 0.0);
    }
    state.ResumeTiming();
    Stream(*pipeline, localised ? sessions.second : sessions.first, placed, searching);
    state.PauseTiming();
    pipeline.reset();
    state.ResumeTiming();
  }
}

// The session that defines the map: every frame is mapped from its odometry.
void BM_DefiningFrame(benchmark::State& state) {
  Accumulated placed, searching;
  StreamOnFreshPipelines(state, Sessions(static_cast<Case>(state.range(0))), false, placed, searching);
  ReportStages(state, placed.times);
}
BENCHMARK(BM_DefiningFrame)->DenseRange(0, 3)->Iterations(1)->Unit(benchmark::kMillisecond);

// A second session from an unknown start, localised in the first one's map. The stage
// counters are per localised frame (the goal's frame); `searching_ms_per_frame` is the
// cost of each frame before the localiser placed the session, and `searching_frames`
// how many there were.
void BM_LocalisedFrame(benchmark::State& state) {
  Accumulated placed, searching;
  StreamOnFreshPipelines(state, Sessions(static_cast<Case>(state.range(0))), true, placed, searching);
  ReportStages(state, placed.times);
  state.counters["searching_frames"] = static_cast<double>(searching.times.frames);
  if (searching.times.frames > 0) {
    state.counters["searching_ms_per_frame"] = searching.times.Total() * 1e3 / static_cast<double>(searching.times.frames);
  }
}
BENCHMARK(BM_LocalisedFrame)->DenseRange(0, 3)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semap
