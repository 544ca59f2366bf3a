// ObjectLearning::Refine: refining with hindsight (refinement.h says the rules).

#include "core/memory/refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "core/memory/object_learning.h"

namespace semap {
namespace {

// One observation as learned: a part of one of the object's models.
struct Atom {
  ModelId model = 0;
  std::size_t part = 0;  // its index in PartsOf(model)
  const Observation* seen = nullptr;
};

std::size_t PartCount(const Observation& model) { return model.parts.empty() ? 1 : model.parts.size(); }
const Observation& PartAt(const Observation& model, std::size_t i) { return model.parts.empty() ? model : model.parts[i]; }

std::vector<Atom> AtomsOf(const LearnedObject& object, const ClusterMemory& memory) {
  std::vector<Atom> atoms;
  for (ModelId m : object.models) {
    const Observation& model = memory.model(m);
    for (std::size_t i = 0; i < PartCount(model); ++i) atoms.push_back({m, i, &PartAt(model, i)});
  }
  return atoms;
}

double Likeness(const GraphOfViews& a, const GraphOfViews& b) {
  if (a.size() == 0 || b.size() == 0) return 0.0;
  return static_cast<double>(IntersectionSize(a, b)) /
         std::sqrt(static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

bool TwoPlacesAtOnce(const Observation& a, const Observation& b, double apart_m) {
  return a.placed && b.placed && a.session_id == b.session_id && (a.position - b.position).norm() > apart_m;
}

// Atoms within `same_place_m` of each other, chained, share a place (-1: not placed).
std::vector<int> PlacesOf(const std::vector<Atom>& atoms, double same_place_m) {
  std::vector<int> parent(atoms.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    for (std::size_t j = i + 1; j < atoms.size(); ++j) {
      const Observation &a = *atoms[i].seen, &b = *atoms[j].seen;
      if (a.placed && b.placed && (a.position - b.position).norm() <= same_place_m) {
        parent[root(static_cast<int>(i))] = root(static_cast<int>(j));
      }
    }
  }
  std::vector<int> place(atoms.size(), -1);
  std::map<int, int> numbered;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (atoms[i].seen->placed) place[i] = numbered.try_emplace(root(static_cast<int>(i)), numbered.size()).first->second;
  }
  return place;
}

// The thing of each place, the biggest place first: each joins the most alike thing none
// of whose places it was seen apart from at once, or starts a thing of its own.
using Conflicts = std::set<std::pair<int, int>>;  // places seen apart at once, smaller first
std::vector<int> ThingOfEachPlace(const Conflicts& conflicts, const std::vector<GraphOfViews>& graph_of_place,
                                  const std::vector<int>& size_of_place) {
  const int places = static_cast<int>(graph_of_place.size());
  std::vector<int> order(places);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size_of_place[a] > size_of_place[b]; });
  std::vector<int> thing_of_place(places, -1);
  std::vector<GraphOfViews> graph_of_thing;
  for (int p : order) {
    int best = -1;
    double best_likeness = -1.0;
    for (int t = 0; t < static_cast<int>(graph_of_thing.size()); ++t) {
      bool apart = false;
      for (int q = 0; q < places && !apart; ++q) apart = thing_of_place[q] == t && conflicts.contains(std::minmax(p, q));
      if (apart) continue;
      if (const double l = Likeness(graph_of_place[p], graph_of_thing[t]); l > best_likeness) {
        best_likeness = l;
        best = t;
      }
    }
    if (best < 0) {
      best = static_cast<int>(graph_of_thing.size());
      graph_of_thing.emplace_back();
    }
    thing_of_place[p] = best;
    graph_of_thing[best] = Union(graph_of_thing[best], graph_of_place[p]);
  }
  return thing_of_place;
}

// Which group of things each atom is of: places seen in one session far apart are two
// things; every other place goes with the thing it is most like. Empty: one thing.
std::vector<int> ThingsOf(const std::vector<Atom>& atoms, const RefineOptions& options) {
  const std::vector<int> place = PlacesOf(atoms, options.same_place_m);
  const int places = place.empty() ? 0 : *std::max_element(place.begin(), place.end()) + 1;
  Conflicts conflicts;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    for (std::size_t j = i + 1; j < atoms.size(); ++j) {
      if (TwoPlacesAtOnce(*atoms[i].seen, *atoms[j].seen, options.apart_m)) conflicts.insert(std::minmax(place[i], place[j]));
    }
  }
  if (conflicts.empty()) return {};
  std::vector<GraphOfViews> graph_of_place(places);
  std::vector<int> size_of_place(places, 0);
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (place[i] < 0) continue;
    graph_of_place[place[i]] = Union(graph_of_place[place[i]], atoms[i].seen->graph);
    ++size_of_place[place[i]];
  }
  const std::vector<int> thing_of_place = ThingOfEachPlace(conflicts, graph_of_place, size_of_place);
  // Observations with no place say nothing against the first thing: they stay with it.
  std::vector<int> thing(atoms.size(), 0);
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (place[i] >= 0) thing[i] = thing_of_place[place[i]];
  }
  return thing;
}

ObjectSighting SightingOf(const Observation& seen, ObjectId object) {
  ObjectSighting s;
  s.object = object;
  s.session_id = seen.session_id;
  s.track_id = seen.track_id;
  s.position = seen.position;
  s.robot_time = seen.ended_at;
  s.seen_at = seen.learned_at;
  s.seen_from = seen.seen_from;
  s.standing = seen.standing;
  return s;
}

// Each thing's sightings, oldest first: its atoms', and those of the object's recent
// sightings that are of no atom (the learner kept no model of an observation wholly
// included in another), each given to the thing of the atom seen nearest it.
std::vector<std::vector<ObjectSighting>> SightingsByThing(const LearnedObject& object, const std::vector<Atom>& atoms,
                                                          const std::vector<int>& thing, int things) {
  std::vector<std::vector<ObjectSighting>> seen(things);
  std::set<std::pair<std::string, uint64_t>> of_atoms;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    of_atoms.emplace(atoms[i].seen->session_id, atoms[i].seen->track_id);
    if (atoms[i].seen->placed) seen[thing[i]].push_back(SightingOf(*atoms[i].seen, object.id));
  }
  for (const ObjectSighting& s : object.recent) {
    if (of_atoms.contains({s.session_id, s.track_id})) continue;
    int nearest = -1;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      if (!atoms[i].seen->placed) continue;
      if (const double d = (atoms[i].seen->position - s.position).norm(); d < best) {
        best = d;
        nearest = thing[i];
      }
    }
    if (nearest >= 0) seen[nearest].push_back(s);
  }
  for (auto& of_thing : seen) {
    std::stable_sort(of_thing.begin(), of_thing.end(),
                     [](const ObjectSighting& x, const ObjectSighting& y) { return x.seen_at < y.seen_at; });
  }
  return seen;
}

// What a join weighs of an object's life: when it was first and last seen, and where in
// each session.
struct Life {
  double first = 0.0, last = 0.0;
  Eigen::Vector2d first_place = Eigen::Vector2d::Zero();
  std::map<std::string, std::vector<Eigen::Vector2d>> places_in_session;
};

Life LifeOf(const LearnedObject& object, const ClusterMemory& memory) {
  Life life;
  life.first = object.created_at;
  life.last = object.last->seen_at;
  life.first_place = object.last->position;
  double earliest = std::numeric_limits<double>::infinity();
  for (const Atom& atom : AtomsOf(object, memory)) {
    const Observation& seen = *atom.seen;
    if (!seen.placed) continue;
    life.places_in_session[seen.session_id].push_back(seen.position);
    if (seen.learned_at < earliest) {
      earliest = seen.learned_at;
      life.first = seen.learned_at;
      life.first_place = seen.position;
    }
  }
  return life;
}

bool SeenApartInOneSession(const Life& a, const Life& b, double apart_m) {
  for (const auto& [session, places] : a.places_in_session) {
    auto other = b.places_in_session.find(session);
    if (other == b.places_in_session.end()) continue;
    for (const Eigen::Vector2d& p : places) {
      for (const Eigen::Vector2d& q : other->second) {
        if ((p - q).norm() > apart_m) return true;
      }
    }
  }
  return false;
}

// Whether the thing of object `before` may be the thing of `after`, moved.
bool MayBeMovedTo(const ObjectMemory& objects, const RefineOptions& options, ObjectId before, const Life& b,
                  ObjectId after, const Life& a) {
  if (b.last >= a.first || objects.HeldApart(before, after)) return false;
  const LearnedObject& earlier = *objects.Find(before);
  const LearnedObject& later = *objects.Find(after);
  if (!earlier.label.empty() && !later.label.empty() && earlier.label != later.label) return false;
  if (SeenApartInOneSession(b, a, options.apart_m)) return false;
  // It left its place: scans saw it gone, or the other first appeared where it stood.
  return objects.Missing(before) || (a.first_place - earlier.last->position).norm() <= options.same_place_m;
}

// The best of some likenesses, and the next (0 when there is none).
std::pair<double, double> BestTwo(const std::vector<double>& likenesses) {
  double best = 0.0, next = 0.0;
  for (double l : likenesses) {
    if (l > best) {
      next = best;
      best = l;
    } else if (l > next) {
      next = l;
    }
  }
  return {best, next};
}

}  // namespace

RefineResult ObjectLearning::Refine(double now) {
  RefineResult result;
  for (const auto& [id, model] : learner_.memory().models()) result.observations += PartCount(model);
  std::vector<ObjectId> live;
  for (const auto& [id, object] : objects_.objects()) {
    if (object.alive() && !object.moves_on_its_own && !object.models.empty()) live.push_back(id);
  }
  for (ObjectId id : live) SplitThings(id, now, result);
  for (std::size_t round = 0; round < refine_options_.max_rounds; ++round) {
    if (JoinMovedThings(now, result) == 0) break;
  }
  // What is now held apart, and the names merged objects carry, cut the learner's links.
  // Only the links: the objects own models, not clusters, so a cluster cut in two leaves
  // every object as it is (SeparateAfterNaming would recognise cut-off parts afresh, and
  // after a few answers a day made a third more objects of the house).
  if (result.objects_split > 0 || result.merges > 0) {
    result.links_cut = learner_.CutForbiddenLinks();
    if (result.links_cut > 0) learner_changed_ = true;
  }
  return result;
}

void ObjectLearning::SplitThings(ObjectId id, double now, RefineResult& result) {
  const LearnedObject& object = objects_.objects().at(id);
  const std::vector<Atom> atoms = AtomsOf(object, learner_.memory());
  const std::vector<int> thing = ThingsOf(atoms, refine_options_);
  const int things = thing.empty() ? 1 : *std::max_element(thing.begin(), thing.end()) + 1;
  if (things < 2) return;
  // The id stays with the thing most of its observations are of.
  std::vector<int> count(things, 0);
  for (int t : thing) ++count[t];
  const int keeper = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  // Models wholly of one thing go with it; a union of several is taken apart after.
  PartsByThing parts_of;
  for (std::size_t i = 0; i < atoms.size(); ++i) parts_of[atoms[i].model][thing[i]].push_back(atoms[i].part);
  std::vector<std::set<ModelId>> whole(things);
  for (const auto& [model, by_thing] : parts_of) {
    if (by_thing.size() == 1) whole[by_thing.begin()->first].insert(model);
  }
  const std::vector<std::vector<ObjectSighting>> seen = SightingsByThing(object, atoms, thing, things);
  std::vector<ObjectId> object_of(things, id);
  for (int t = 0; t < things; ++t) {
    if (t == keeper) continue;
    object_of[t] = objects_.SplitOff(id, whole[t], seen[t], seen[keeper], now, result.events);
    for (const ObjectSighting& s : seen[t]) result.moved.push_back({s.session_id, s.track_id, object_of[t]});
    ++result.parts_split_off;
  }
  // Every two of the things were seen in two places at once (ThingsOf), not only each
  // with the one that kept the id.
  for (int a = 0; a < things; ++a) {
    for (int b = a + 1; b < things; ++b) objects_.HoldApart(object_of[a], object_of[b]);
  }
  ++result.objects_split;
  TakeApartUnions(parts_of, object_of, result);
  learner_changed_ = true;
}

void ObjectLearning::TakeApartUnions(const PartsByThing& parts_of, const std::vector<ObjectId>& object_of,
                                     RefineResult& result) {
  for (const auto& [model, by_thing] : parts_of) {
    if (by_thing.size() < 2) continue;
    std::vector<std::vector<std::size_t>> groups;
    std::vector<ObjectId> owners;
    for (const auto& [t, parts] : by_thing) {
      groups.push_back(parts);
      owners.push_back(object_of[t]);
    }
    absl::StatusOr<std::vector<ModelId>> made = learner_.SplitModel(model, groups);
    if (!made.ok()) continue;  // cannot happen: the groups are the model's own parts
    std::vector<std::pair<ModelId, ObjectId>> owned_by;
    for (std::size_t g = 0; g < made->size(); ++g) owned_by.emplace_back((*made)[g], owners[g]);
    objects_.ReplaceModel(model, owned_by, learner_.memory());
    ++result.models_taken_apart;
  }
}

std::vector<MayBeMoved> ObjectLearning::MovedThingPairs() const {
  std::map<ObjectId, Life> lives;
  for (const auto& [id, object] : objects_.objects()) {
    if (object.alive() && !object.moves_on_its_own && object.last && !object.models.empty()) {
      lives.emplace(id, LifeOf(object, learner_.memory()));
    }
  }
  std::vector<MayBeMoved> pairs;
  for (const auto& [after, life] : lives) {
    for (const ObjectMemory::Match& match : objects_.AlikeOthers(after, refine_options_.most_compared)) {
      auto before = lives.find(match.object);
      if (before == lives.end() || !MayBeMovedTo(objects_, refine_options_, match.object, before->second, after, life)) {
        continue;
      }
      pairs.push_back({match.object, after, match.likeness});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const MayBeMoved& x, const MayBeMoved& y) { return x.likeness > y.likeness; });
  return pairs;
}

std::size_t ObjectLearning::JoinMovedThings(double now, RefineResult& result) {
  const RefineOptions& bars = refine_options_;
  const std::vector<MayBeMoved> pairs = MovedThingPairs();
  std::map<ObjectId, std::vector<double>> of_before, of_after;
  for (const MayBeMoved& pair : pairs) {
    of_before[pair.before].push_back(pair.likeness);
    of_after[pair.after].push_back(pair.likeness);
  }
  std::set<ObjectId> merged;
  for (const MayBeMoved& pair : pairs) {
    if (merged.contains(pair.before) || merged.contains(pair.after) || pair.likeness < bars.join_likeness) continue;
    const auto [best_after, next_after] = BestTwo(of_before.at(pair.before));
    const auto [best_before, next_before] = BestTwo(of_after.at(pair.after));
    // Each other's first choice, clearly ahead of the next on both sides.
    if (pair.likeness < best_after || pair.likeness < best_before) continue;
    if (pair.likeness < bars.join_ratio * std::max(next_after, next_before)) continue;
    if (objects_.Merge(pair.before, pair.after, now, result.events) == 0) continue;
    merged.insert(pair.before);
    merged.insert(pair.after);
    ++result.merges;
  }
  return merged.size() / 2;
}

}  // namespace semap
