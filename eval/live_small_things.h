#ifndef SEMAP_EVAL_LIVE_SMALL_THINGS_H_
#define SEMAP_EVAL_LIVE_SMALL_THINGS_H_

#include <cstdint>
#include <set>
#include <vector>

#include "eval/experiment_output.h"
#include "eval/live_truth.h"
#include "robot-agent/sim/scenario.h"
#include "semap/v1/objects.pb.h"

namespace semap::eval {

// The small things on tops (issue 29: the mug on the table), scored apart from the
// laser's things: only the camera sees them.
struct SmallThingWhereIs {
  int32_t truth = 0;
  double error_m = -1.0;  // of WhereIs's first place; < 0: no object, or no answer
  // The object's last standing says it stands on a surface within on_surface_tolerance_m
  // of the top's true height.
  bool on_its_surface = false;
};

struct SmallThingScores {
  int things = 0;  // small things in the world at the end
  LiveCounts counts;  // over the observations of small things; learned: objects holding any
  int where_is_objects = 0, where_is_within = 0, on_its_surface = 0;
};

inline constexpr double kOnSurfaceToleranceM = 0.1;

// Whether WhereIs's answer for a small thing standing on a top at `elevation_m` says so.
bool OnItsSurface(const v1::WhereIsResponse& answer, double elevation_m);

// The truth ids of the small things the runner places.
std::set<int32_t> SmallThingIds(const sim::ScenarioRunner& runner);

SmallThingScores ScoreSmallThings(const std::set<int32_t>& small, const std::vector<LearnedObservation>& learned,
                                  const std::vector<SmallThingWhereIs>& where_is, double tolerance_m,
                                  uint32_t min_views);

// "live_small": a row per seed, and live_small_* headlines (min, mean, max).
ExperimentOutput SmallThingsOutput(const std::vector<std::pair<uint64_t, SmallThingScores>>& seeds);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_LIVE_SMALL_THINGS_H_
