#include "eval/live_small_things.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "absl/strings/str_cat.h"

namespace semap::eval {

bool OnItsSurface(const v1::WhereIsResponse& answer, double elevation_m) {
  const v1::Standing& standing = answer.object().last_standing();
  return standing.support() == v1::Standing::SUPPORT_SURFACE &&
         std::abs(standing.support_height() - elevation_m) <= kOnSurfaceToleranceM;
}

std::set<int32_t> SmallThingIds(const sim::ScenarioRunner& runner) {
  std::set<int32_t> small;
  for (const sim::RunPlan& run : runner.runs()) {
    for (const sim::Placed& p : run.objects) {
      if (p.type->small) small.insert(p.id);
    }
  }
  return small;
}

SmallThingScores ScoreSmallThings(const std::set<int32_t>& small, const std::vector<LearnedObservation>& learned,
                                  const std::vector<SmallThingWhereIs>& where_is, double tolerance_m,
                                  uint32_t min_views) {
  std::vector<LearnedObservation> of_small;
  std::copy_if(learned.begin(), learned.end(), std::back_inserter(of_small),
               [&](const LearnedObservation& o) { return small.contains(o.truth); });
  std::set<uint64_t> holding;
  for (const LearnedObservation& o : of_small) {
    if (o.live_object != 0) holding.insert(o.live_object);
  }
  SmallThingScores scores;
  scores.things = static_cast<int>(small.size());
  scores.counts = CountLive(of_small, static_cast<int>(holding.size()), min_views, std::nullopt);
  for (const SmallThingWhereIs& w : where_is) {
    ++scores.where_is_objects;
    scores.where_is_within += w.error_m >= 0.0 && w.error_m <= tolerance_m;
    scores.on_its_surface += w.on_its_surface;
  }
  return scores;
}

ExperimentOutput SmallThingsOutput(const std::vector<std::pair<uint64_t, SmallThingScores>>& seeds) {
  ExperimentOutput out;
  out.name = "live_small";
  out.table.header = {"seed", "small_things", "seen", "observations", "objects", "objects_per_seen", "corrupted",
                      "misattributed_share", "where_is_objects", "where_is_within", "on_its_surface"};
  for (const auto& [seed, s] : seeds) {
    const LiveCounts& c = s.counts;
    out.table.rows.push_back({absl::StrCat(seed), absl::StrCat(s.things), absl::StrCat(c.distinct),
                              absl::StrCat(c.observations), absl::StrCat(c.learned),
                              absl::StrCat(Share(c.learned, c.distinct)), absl::StrCat(c.corrupted),
                              absl::StrCat(Share(c.misattributed, c.attributed)), absl::StrCat(s.where_is_objects),
                              absl::StrCat(s.where_is_within), absl::StrCat(s.on_its_surface)});
  }
  auto minmean = [&](const std::string& name, const std::function<double(const SmallThingScores&)>& value) {
    std::vector<double> values;
    for (const auto& [seed, s] : seeds) values.push_back(value(s));
    AddMinMeanMax("live_small_" + name, values, out.headline);
  };
  minmean("seen_share", [](const SmallThingScores& s) { return Share(s.counts.distinct, s.things); });
  minmean("objects_per_seen", [](const SmallThingScores& s) { return Share(s.counts.learned, s.counts.distinct); });
  minmean("corrupted_share", [](const SmallThingScores& s) { return Share(s.counts.corrupted, s.counts.learned); });
  minmean("where_is_within", [](const SmallThingScores& s) { return Share(s.where_is_within, s.where_is_objects); });
  minmean("on_its_surface", [](const SmallThingScores& s) { return Share(s.on_its_surface, s.where_is_objects); });
  return out;
}

}  // namespace semap::eval
