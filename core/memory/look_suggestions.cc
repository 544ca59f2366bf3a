#include "core/memory/look_suggestions.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace semap {
namespace {

// Whether a look at the object can tell anything (it is where it was last seen), and it is
// within reach: its route round it stays inside the window routes are planned in.
bool Lookable(const ObjectMemory& objects, const LearnedObject& o, const Eigen::Vector2d& from,
              const LookOptions& options) {
  if (!o.alive() || !o.last || o.moves_on_its_own || objects.Missing(o.id)) return false;
  const Eigen::Vector2d offset = (o.last->position - from).cwiseAbs();
  return offset.maxCoeff() + options.look_radius_m + options.radius_step_m * options.radius_tries < options.reach_m;
}

using Found = std::map<ObjectId, LookSuggestion>;

LookSuggestion& Entry(Found& found, ObjectId id) {
  LookSuggestion& s = found[id];
  s.object = id;
  return s;
}

// The live objects that pass `keep`, the most recently seen first, at most `most`.
std::vector<const LearnedObject*> NewestFirst(const ObjectMemory& objects,
                                              const std::function<bool(const LearnedObject&)>& keep, std::size_t most) {
  std::vector<const LearnedObject*> kept;
  for (const auto& [id, o] : objects.objects()) {
    if (o.alive() && o.last && keep(o)) kept.push_back(&o);
  }
  std::sort(kept.begin(), kept.end(),
            [](const LearnedObject* a, const LearnedObject* b) { return a->last->seen_at > b->last->seen_at; });
  if (kept.size() > most) kept.resize(most);
  return kept;
}

// What appeared since an object was seen gone, and is like it, may be that thing.
void AddMayBeGoneThings(const ObjectMemory& objects, const Eigen::Vector2d& from, const LookOptions& options,
                        Found& found) {
  const auto gone = NewestFirst(objects, [&](const LearnedObject& o) { return objects.Missing(o.id); },
                                options.most_compared);
  for (const LearnedObject* g : gone) {
    for (const ObjectMemory::GoneCandidate& c : objects.WhereGoneMayBe(g->id, options.gone_candidates)) {
      const LearnedObject* candidate = objects.Find(c.object);
      if (candidate == nullptr || !Lookable(objects, *candidate, from, options) || c.likeness <= 0) continue;
      LookSuggestion& s = Entry(found, c.object);
      if (s.reasons.empty() || c.likeness > s.related_likeness) {
        s.reasons = {LookReason::kMayBeGoneThing};
        s.related = g->id;
        s.related_likeness = c.likeness;
      }
    }
  }
}

// An object as alike another as one thing seen twice may be it.
void AddAlikeOthers(const ObjectMemory& objects, const std::vector<const LearnedObject*>& near,
                    const LookOptions& options, Found& found) {
  for (const LearnedObject* o : near) {
    if (found.contains(o->id)) continue;
    const std::vector<ObjectMemory::Match> alike = objects.AlikeOthers(o->id, 1);
    if (alike.empty() || alike.front().likeness < options.alike_likeness) continue;
    LookSuggestion& s = Entry(found, o->id);
    s.reasons = {LookReason::kAlikeAnother};
    s.related = alike.front().object;
    s.related_likeness = alike.front().likeness;
  }
}

void Prioritise(const ObjectMemory& objects, const LookOptions& options, Found& found) {
  for (auto& [id, s] : found) {
    const LearnedObject& o = *objects.Find(id);
    s.seen_from = o.seen_from;
    for (LookReason r : s.reasons) {
      if (r == LookReason::kMayBeGoneThing) s.priority += options.gone_weight;
      if (r == LookReason::kAlikeAnother) s.priority += options.alike_weight;
      if (r == LookReason::kPartlySeen) s.priority += options.unseen_weight * (1.0 - SeenShare(o.seen_from));
    }
  }
}

// The objects whose identity is unsettled, with their reasons and priority; no routes.
// Bounded: at most most_compared gone objects and most_compared within reach are read.
Found Unsettled(const ObjectMemory& objects, const Eigen::Vector2d& from, const LookOptions& options) {
  Found found;
  AddMayBeGoneThings(objects, from, options, found);
  const auto near = NewestFirst(objects, [&](const LearnedObject& o) { return Lookable(objects, o, from, options); },
                                options.most_compared);
  AddAlikeOthers(objects, near, options, found);
  for (const LearnedObject* o : near) {
    if (SeenShare(o->seen_from) < options.settled_share) Entry(found, o->id).reasons.push_back(LookReason::kPartlySeen);
  }
  Prioritise(objects, options, found);
  return found;
}

std::string Why(const LookSuggestion& s) {
  std::vector<std::string> parts;
  for (LookReason r : s.reasons) {
    switch (r) {
      case LookReason::kMayBeGoneThing:
        parts.push_back(absl::StrFormat("it appeared after object %d was seen gone, and is %.2f alike it", s.related,
                                        s.related_likeness));
        break;
      case LookReason::kAlikeAnother:
        parts.push_back(absl::StrFormat("it is %.2f alike object %d: they may be one thing", s.related_likeness,
                                        s.related));
        break;
      case LookReason::kPartlySeen:
        parts.push_back(absl::StrFormat("seen from %d of %d sides where it stands", SectorCount(s.seen_from),
                                        kViewSectors));
        break;
    }
  }
  return absl::StrJoin(parts, "; ");
}

// The sides a look goes round: those not yet seen, or all when all were (a look then
// shows the whole thing again, for its identity).
std::vector<int> SidesToSee(ViewSectors seen) {
  std::vector<int> sides;
  for (int k = 0; k < kViewSectors; ++k) {
    if ((seen & (ViewSectors{1} << k)) == 0) sides.push_back(k);
  }
  if (sides.empty()) {
    for (int k = 0; k < kViewSectors; ++k) sides.push_back(k);
  }
  return sides;
}

struct ArcPoint {
  double angle = 0.0;  // seen from the thing
  double radius = 0.0;
};

Eigen::Vector2d PointAt(const Eigen::Vector2d& centre, double angle, double radius) {
  return centre + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

// For each side, the drivable points at sensing distance, in the order tried.
std::vector<std::vector<ArcPoint>> SidePoints(const Eigen::Vector2d& centre, const std::vector<int>& sides,
                                              const FreeSpace& space, const LookOptions& options) {
  std::vector<std::vector<ArcPoint>> points;
  for (int side : sides) {
    const double angle = SectorMiddle(side);
    std::vector<ArcPoint> tries;
    for (int t = 0; t < options.radius_tries; ++t) {
      // radius, radius - step, radius + step, radius - 2 step, ...
      const double offset = options.radius_step_m * ((t + 1) / 2) * (t % 2 == 1 ? -1.0 : 1.0);
      const double r = options.look_radius_m + offset;
      if (r > 0 && space.Passable(PointAt(centre, angle, r))) tries.push_back({angle, r});
    }
    if (!tries.empty()) points.push_back(std::move(tries));
  }
  return points;
}

// Of each side's points, the first the robot reaches.
std::vector<ArcPoint> ReachableSides(const Eigen::Vector2d& centre, const std::vector<std::vector<ArcPoint>>& sides,
                                     const FreeSpace::Reach& reach) {
  std::vector<ArcPoint> points;
  for (const std::vector<ArcPoint>& tries : sides) {
    for (const ArcPoint& p : tries) {
      if (reach.Reaches(PointAt(centre, p.angle, p.radius))) {
        points.push_back(p);
        break;
      }
    }
  }
  return points;
}

// The arc from a to b (a left out, b included), about around_step_rad apart; empty when
// it does not stay clear.
std::vector<Eigen::Vector2d> ArcBetween(const ArcPoint& a, const ArcPoint& b, const Eigen::Vector2d& centre,
                                        const FreeSpace& space, const LookOptions& options) {
  // Anticlockwise, as the points are sorted: the short way round could run back over
  // another leg's ground.
  double turn = b.angle - a.angle;
  if (turn <= 0) turn += 2 * std::numbers::pi;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / options.around_step_rad)));
  std::vector<Eigen::Vector2d> arc;
  Eigen::Vector2d previous = PointAt(centre, a.angle, a.radius);
  for (int k = 1; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    const Eigen::Vector2d next = PointAt(centre, a.angle + f * turn, a.radius + f * (b.radius - a.radius));
    if (!space.Clear(previous, next)) return {};
    arc.push_back(next);
    previous = next;
  }
  return arc;
}

// The widest run of reachable sides joined by clear arcs, driven from whichever end the
// robot reaches sooner: walls and furniture often leave a thing open on one side only,
// and a route that stops where its arc meets them would look at one side again.
std::vector<Eigen::Vector2d> WidestClearArc(std::vector<ArcPoint> points, const Eigen::Vector2d& centre,
                                            const FreeSpace& space, const FreeSpace::Reach& reach,
                                            const LookOptions& options) {
  std::sort(points.begin(), points.end(), [](const ArcPoint& a, const ArcPoint& b) { return a.angle < b.angle; });
  const std::size_t n = points.size();
  // leg[i]: the clear arc from point i to point i + 1 (cyclic), empty when blocked.
  std::vector<std::vector<Eigen::Vector2d>> leg(n);
  for (std::size_t i = 0; n > 1 && i < n; ++i) leg[i] = ArcBetween(points[i], points[(i + 1) % n], centre, space, options);
  // Runs start after a blocked leg; with none blocked the circle starts anywhere.
  std::size_t best_start = 0, best_legs = 0;
  const bool all_clear = n > 1 && std::all_of(leg.begin(), leg.end(), [](const auto& l) { return !l.empty(); });
  for (std::size_t start = 0; start < n && !all_clear; ++start) {
    if (n > 1 && leg[(start + n - 1) % n].size() != 0) continue;  // not the start of a run
    std::size_t legs = 0;
    while (legs + 1 < n && !leg[(start + legs) % n].empty()) ++legs;
    if (legs >= best_legs) {
      best_legs = legs;
      best_start = start;
    }
  }
  if (all_clear) best_legs = n - 1;
  std::vector<Eigen::Vector2d> arc{PointAt(centre, points[best_start].angle, points[best_start].radius)};
  for (std::size_t k = 0; k < best_legs; ++k) {
    const std::vector<Eigen::Vector2d>& l = leg[(best_start + k) % n];
    arc.insert(arc.end(), l.begin(), l.end());
  }
  if (reach.DistanceTo(arc.back()) < reach.DistanceTo(arc.front())) std::reverse(arc.begin(), arc.end());
  return arc;
}

double Length(const std::vector<Eigen::Vector2d>& line) {
  double length = 0;
  for (std::size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  return length;
}

// Poses along the points, each heading to the next; the last keeps the heading it came in on.
std::vector<Pose2> Headed(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Pose2> poses;
  double heading = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i + 1 < points.size()) {
      const Eigen::Vector2d d = points[i + 1] - points[i];
      if (d.norm() > 0) heading = std::atan2(d.y(), d.x());
    }
    poses.push_back({points[i].x(), points[i].y(), heading});
  }
  return poses;
}

// The route of one look from `begin`, or false when no side can be reached by driving.
bool PlanRoute(const Eigen::Vector2d& centre, const FreeSpace& space, const Eigen::Vector2d& begin,
               const LookOptions& options, LookSuggestion& s) {
  const std::vector<std::vector<ArcPoint>> sides = SidePoints(centre, SidesToSee(s.seen_from), space, options);
  std::vector<Eigen::Vector2d> targets;
  for (const std::vector<ArcPoint>& tries : sides) {
    for (const ArcPoint& p : tries) targets.push_back(PointAt(centre, p.angle, p.radius));
  }
  if (targets.empty()) return false;
  const FreeSpace::Reach reach = space.From(begin, targets);
  std::vector<ArcPoint> points = ReachableSides(centre, sides, reach);
  if (points.empty()) return false;
  const std::vector<Eigen::Vector2d> arc = WidestClearArc(std::move(points), centre, space, reach, options);
  std::vector<Eigen::Vector2d> approach = reach.PathTo(arc.front());
  if (approach.empty()) return false;
  s.approach_m = Length(approach);
  s.look_m = Length(arc);
  // The robot stands at the only side it can reach: a route of no metres shows nothing.
  if (s.approach_m + s.look_m <= 0) return false;
  approach.pop_back();  // the arc's first point
  approach.insert(approach.end(), arc.begin(), arc.end());
  s.route = Headed(approach);
  return true;
}

}  // namespace

const char* LookReasonName(LookReason reason) {
  switch (reason) {
    case LookReason::kMayBeGoneThing: return "may_be_gone_thing";
    case LookReason::kAlikeAnother: return "alike_another";
    case LookReason::kPartlySeen: return "partly_seen";
  }
  return "?";
}

absl::StatusOr<std::vector<LookSuggestion>> SuggestLooks(const ObjectMemory& objects, const OccupancyGrid& grid,
                                                         const Pose2& from, std::size_t limit,
                                                         const LookOptions& options) {
  absl::StatusOr<FreeSpace> map_space =
      FreeSpace::Of(grid, options.free_space, FreeSpace::Window{from.translation(), options.reach_m});
  if (!map_space.ok()) return map_space.status();
  const std::optional<Eigen::Vector2d> start = map_space->NearestPassable(from.translation(), options.start_search_m);
  if (!start) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "from (%.2f, %.2f) is not within %.1f m of the map's known free space", from.x, from.y, options.start_search_m));
  }
  std::map<ObjectId, LookSuggestion> unsettled = Unsettled(objects, *start, options);
  std::vector<LookSuggestion> ranked;
  for (auto& [id, s] : unsettled) ranked.push_back(std::move(s));
  std::vector<LookSuggestion> looks;
  Eigen::Vector2d here = *start;
  // Worth, less the way there: the next look is the best of the rest from where the
  // robot will stand.
  auto worth = [&](const LookSuggestion& s) {
    return s.priority - options.metre_weight * (objects.Find(s.object)->last->position - here).norm();
  };
  std::size_t attempts = 0;
  while (!ranked.empty() && looks.size() < limit && attempts++ < options.attempts_per_look * limit) {
    auto best = std::max_element(ranked.begin(), ranked.end(),
                                 [&](const LookSuggestion& a, const LookSuggestion& b) { return worth(a) < worth(b); });
    LookSuggestion s = std::move(*best);
    ranked.erase(best);
    // The thing looked at is kept clear of, and so is not driven through; its route is
    // planned with its disc closed, from where the last route ended.
    const Eigen::Vector2d centre = objects.Find(s.object)->last->position;
    FreeSpace space = *map_space;
    space.Close(centre, options.object_clearance_m);
    const std::optional<Eigen::Vector2d> begin = space.NearestPassable(here, options.start_search_m);
    if (!begin || !PlanRoute(centre, space, *begin, options, s)) continue;
    s.why = Why(s);
    looks.push_back(std::move(s));
    here = looks.back().route.back().translation();
  }
  return looks;
}

}  // namespace semap
