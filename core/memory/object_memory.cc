#include "core/memory/object_memory.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/memory/label_check.h"

namespace semap {
namespace {

// Where the observation was made, if that is known.
std::optional<Eigen::Vector2d> SeenAt(const ObjectMemory::Where& where) {
  return where.known ? std::optional<Eigen::Vector2d>(where.position) : std::nullopt;
}

}  // namespace

std::vector<ObjectMemory::Match> ObjectMemory::Recognise(const GraphOfViews& g, std::size_t limit) const {
  if (g.size() == 0) return {};
  std::vector<Match> matches;
  // Most observations have no camera words: the colour index is asked only when they do.
  const auto colour_words = static_cast<double>(std::count_if(
      g.nodes().begin(), g.nodes().end(), [](const Word& w) { return w.type == DescriptorType::kColour; }));
  const std::map<ObjectId, std::size_t> colour =
      colour_words > 0 ? index_.SharedWords(g, DescriptorType::kColour) : std::map<ObjectId, std::size_t>{};
  for (const auto& [object, shared] : index_.Shared(g)) {
    const double n = static_cast<double>(shared), size = static_cast<double>(index_.Size(object));
    Match match{object, n / static_cast<double>(g.size()), n / std::sqrt(static_cast<double>(g.size()) * size)};
    if (auto c = colour.find(object); c != colour.end()) {
      match.colour_likeness = static_cast<double>(c->second) /
                              std::sqrt(colour_words * static_cast<double>(index_.Words(object, DescriptorType::kColour)));
    }
    matches.push_back(match);
  }
  std::sort(matches.begin(), matches.end(), [](const Match& a, const Match& b) {
    return a.likeness != b.likeness ? a.likeness > b.likeness : a.object < b.object;
  });
  if (matches.size() > limit) matches.resize(limit);
  return matches;
}

ObjectMemory::StepResult ObjectMemory::Apply(const LearnResult& learned, const std::vector<Match>& before,
                                             const ClusterMemory& memory, const Where& where) {
  StepResult result;
  result.score = before.empty() ? 0.0 : before.front().inclusion;
  result.recognised = before.empty() ? 0 : before.front().object;
  result.candidates = Candidates(before, where);
  Step step;
  step.memory = &memory;
  step.candidate = learned.kept ? learned.kept_as : 0;
  step.candidate_rule = learned.kept ? JoinRule::kNone : JoinRule::kIncluded;
  std::vector<std::pair<ObjectId, ObjectId>> linked;
  FollowMerges(step, learned, linked);
  for (ModelId m : learned.changes.removed_models) Disown(step, m);
  for (const auto& [a, b] : linked) {
    if (Find(a) && Find(b) && Find(a) != Find(b)) MergeObjects(Find(a)->id, Find(b)->id, where.now, step.events);
  }
  // The new observation goes first where appearance and place say it belongs; only when
  // they do not say does the learner's clustering decide.
  const ModelId holder = learned.kept ? learned.kept_as : learned.discarded_into;
  if (learned.kept && !OwnerOf(holder)) {
    if (const JoinDecision decided = Decide(before, SeenAt(where), where.moving); decided.object != 0) {
      Own(step, holder, decided.object);
      step.candidate_rule = decided.rule;
    }
  }
  // Clusters settle in an object by their models; what is left is recognised below.
  std::vector<Orphan> orphans;
  for (const ClusterChange& change : learned.changes.clusters) {
    if (!memory.clusters().contains(change.cluster)) continue;
    const bool separated = change.kind == ClusterChange::Kind::kSplitFrom && !change.cut_for_size;
    SettleCluster(step, change.cluster, separated, where.now, orphans);
  }
  for (const Orphan& orphan : orphans) ResolveOrphan(step, orphan, before, where);
  result.object = OwnerOf(holder);
  result.rule = result.object != 0 ? step.candidate_rule : JoinRule::kNone;
  if (where.known && where.moving) {
    people_.Add(where.position, where.now);
    dirty_.people = true;
  }
  if (result.object != 0 && where.moving && !objects_.at(result.object).moves_on_its_own) {
    objects_.at(result.object).moves_on_its_own = true;
    dirty_.objects.insert(result.object);
  }
  if (result.object != 0 && where.known) {
    ObjectSighting sighting{result.object, where.session_id, where.track_id, where.position,
                            where.robot_time, where.now, result.score, false, where.seen_from, where.standing};
    AddSighting(objects_.at(result.object), sighting, step.events);
    result.sighting = objects_.at(result.object).last;
  }
  ForgetEmpty(step.shrunk, where.now, step.events);
  result.events = std::move(step.events);
  return result;
}

void ObjectMemory::FollowMerges(Step& step, const LearnResult& learned,
                                std::vector<std::pair<ObjectId, ObjectId>>& linked) {
  // A candidate that replaced a model it wholly includes takes the model's place; one
  // that replaced models of two objects links them only if it is also alike both (a
  // long track can include a short view of anything).
  for (const LearnResult::Replacement& r : learned.replaced) {
    const ObjectId a = OwnerOf(r.model), b = OwnerOf(r.candidate);
    Disown(step, r.model);
    if (a && !b) {
      Own(step, r.candidate, a);
      if (r.candidate == step.candidate) step.candidate_rule = JoinRule::kReplaced;
    }
    if (a && b && a != b && r.similarity >= options_.merge_min_similarity) linked.emplace_back(a, b);
  }
  // A union of two models belongs where its parts did; parts of two objects link them.
  for (const LearnResult::Merge& merge : learned.merges) {
    const ObjectId a = OwnerOf(merge.first), b = OwnerOf(merge.second);
    Disown(step, merge.first);
    Disown(step, merge.second);
    if (const ObjectId target = a ? a : b) {
      Own(step, merge.merged, target);
      if (merge.merged == step.candidate) step.candidate_rule = JoinRule::kReplaced;
    }
    if (a && b && a != b) linked.emplace_back(a, b);
  }
}

void ObjectMemory::SettleCluster(Step& step, ClusterId cluster, bool separated, double now,
                                 std::vector<Orphan>& orphans) {
  const ClusterMemory& memory = *step.memory;
  const std::set<ModelId>& members = memory.clusters().at(cluster).members;
  // Objects whose models the learner links strongly within the cluster become one.
  for (ModelId m : members) {
    for (const auto& [n, weight] : memory.Edges(m)) {
      if (weight < options_.merge_min_similarity || !members.contains(n)) continue;
      const ObjectId a = OwnerOf(m), b = OwnerOf(n);
      if (a && b && a != b) MergeObjects(a, b, now, step.events);
    }
  }
  std::set<ObjectId> owners;
  for (ModelId m : members) {
    if (const ObjectId o = OwnerOf(m)) owners.insert(o);
  }
  // A part separated from the rest of its object is recognised afresh; a cluster that is
  // all its object has is not a part of anything.
  const bool part_of_more = separated && owners.size() == 1 &&
                            std::any_of(objects_.at(*owners.begin()).models.begin(),
                                        objects_.at(*owners.begin()).models.end(),
                                        [&](ModelId m) { return !members.contains(m); });
  if (owners.empty() || part_of_more) {
    orphans.push_back({cluster, owners.empty() ? 0 : *owners.begin(), members});
    return;
  }
  // A new model joins the object of the model it is most alike, if alike enough: the
  // learner links far weaker similarities (thesis: 0.01) than make two views one object.
  std::set<ModelId> leftover;
  for (ModelId m : members) {
    if (OwnerOf(m)) continue;
    ObjectId nearest = 0;
    double strongest = 0.0;
    for (const auto& [n, weight] : memory.Edges(m)) {
      if (OwnerOf(n) && weight > strongest) {
        strongest = weight;
        nearest = OwnerOf(n);
      }
    }
    if (nearest && strongest >= options_.join_min_similarity) {
      Own(step, m, nearest);
      if (m == step.candidate) step.candidate_rule = JoinRule::kLearnerLink;
    } else {
      leftover.insert(m);
    }
  }
  if (!leftover.empty()) orphans.push_back({cluster, 0, leftover});
}

void ObjectMemory::ResolveOrphan(Step& step, const Orphan& orphan, const std::vector<Match>& before,
                                 const Where& where) {
  const bool holds_candidate = orphan.models.contains(step.candidate);
  std::vector<Match> matches;
  std::optional<Eigen::Vector2d> seen_at;
  if (holds_candidate) {
    matches = before;
    seen_at = SeenAt(where);
  } else {
    // A separated part is compared with what its object holds without it.
    for (ModelId m : orphan.models) Disown(step, m);
    matches = Recognise(step.memory->clusters().at(orphan.cluster).merged.ToGraph());
  }
  const JoinDecision decided = Decide(matches, seen_at, holds_candidate && where.moving);
  ObjectId target = decided.object;
  if (holds_candidate) step.candidate_rule = target != 0 ? decided.rule : JoinRule::kNew;
  if (target == 0) {
    target = NewObject(where.now, orphan.left);
    step.events.push_back({orphan.left ? ObjectEvent::Kind::kSplit : ObjectEvent::Kind::kNew, target,
                           orphan.left ? std::vector<ObjectId>{orphan.left} : std::vector<ObjectId>{}, where.now});
  }
  for (ModelId m : orphan.models) Own(step, m, target);
}

JoinDecision ObjectMemory::Decide(const std::vector<Match>& matches, const std::optional<Eigen::Vector2d>& seen_at,
                                  bool moving) const {
  // The policy reads down to its lowest bar, and one candidate below it: the runner-up the
  // gone-ahead rule weighs the best against. Matches made before a merge can name one
  // object twice: it counts once, at its best.
  const JoinOptions& bars = options_.join;
  const double lowest = std::min({bars.join_likeness_near, bars.join_likeness_missing, bars.gone_ahead_likeness});
  std::vector<JoinCandidate> candidates;
  std::set<ObjectId> seen;
  for (const Match& match : matches) {  // best first
    const LearnedObject* object = Find(match.object);
    if (!object || !seen.insert(object->id).second) continue;
    // What walks is not the armchair it passed: it joins only what moves on its own.
    if (moving && !object->moves_on_its_own) continue;
    candidates.push_back({object->id, match.likeness, SeenWhereItWas(*object, seen_at), Missing(object->id)});
    if (match.likeness < lowest) break;
  }
  return DecideJoin(candidates, moving, options_.join);
}

std::vector<ObjectEvent> ObjectMemory::LookedAtPlace(ObjectId id, PlaceLook look, double now) {
  std::vector<ObjectEvent> events;
  const LearnedObject* object = Find(id);
  if (options_.absence.scans_to_miss <= 0 || object == nullptr || !object->last || object->moves_on_its_own ||
      look == PlaceLook::kNotSeen || Missing(object->id)) {
    return events;
  }
  PlaceWatch& watch = watched_[object->id];
  if (look == PlaceLook::kSomethingThere) {
    watch = {0, now};
    return events;
  }
  if (++watch.seen_through != options_.absence.scans_to_miss) return events;
  objects_.at(object->id).seen_gone_at = now;
  dirty_.objects.insert(object->id);
  // Just found gone: if it turned up elsewhere since it was last known to be here, that
  // thing is this one.
  const std::vector<GoneCandidate> appeared = AppearedSince(*object, std::max(object->last->seen_at, watch.last_there));
  if (appeared.empty()) return events;
  const double next = appeared.size() > 1 ? appeared[1].likeness : 0.0;
  // Below the bar, the choice must be obvious: far ahead of the others that appeared. (Also
  // asking that the one that appeared be far more like it than like anything else known
  // refused a right merge on the house's days and kept a wrong one: docs/results.md.)
  if (appeared[0].likeness >= options_.join.join_likeness_missing || ClearlyAhead(appeared[0].likeness, next, options_.join)) {
    MergeObjects(object->id, appeared[0].object, now, events);
  }
  return events;
}

namespace {

bool OnASurface(const LearnedObject& object) {
  return object.last && object.last->standing.known && object.last->standing.support == Support::kSurface;
}

}  // namespace

std::vector<ObjectEvent> ObjectMemory::LookAround(const LaserScan& scan, const Pose2& map_from_robot, double now) {
  std::vector<ObjectEvent> events;
  const AbsenceOptions& absence = options_.absence;
  if (absence.scans_to_miss <= 0) return events;
  std::vector<std::pair<ObjectId, PlaceLook>> looks;
  for (const auto& [id, place] : LastPlaces()) {
    if ((place - map_from_robot.translation()).squaredNorm() > absence.max_distance_m * absence.max_distance_m) {
      continue;
    }
    // Gone already, or never counted gone (one look-up: this runs for every scan).
    const LearnedObject& object = objects_.at(id);
    // A thing on a table stands above the laser's plane: beams passing under the top say
    // nothing of it.
    if (object.seen_gone_at > 0.0 || object.moves_on_its_own || OnASurface(object)) continue;
    const PlaceLook look = LookAtPlace(scan, map_from_robot, place, absence);
    if (look != PlaceLook::kNotSeen) looks.emplace_back(id, look);
  }
  // Apart from the loop above: a merge changes the objects it walks.
  for (const auto& [id, look] : looks) {
    std::vector<ObjectEvent> merged = LookedAtPlace(id, look, now);
    events.insert(events.end(), merged.begin(), merged.end());
  }
  return events;
}

const std::vector<std::pair<ObjectId, Eigen::Vector2d>>& ObjectMemory::LastPlaces() const {
  if (last_places_stale_) {
    last_places_.clear();
    for (const auto& [id, object] : objects_) {
      if (object.alive() && object.last) last_places_.emplace_back(id, object.last->position);
    }
    last_places_stale_ = false;
  }
  return last_places_;
}

bool ObjectMemory::Missing(ObjectId id) const {
  if (options_.absence.scans_to_miss <= 0) return false;
  const LearnedObject* object = Find(id);
  return object != nullptr && !object->moves_on_its_own && object->seen_gone_at > 0.0;
}

bool ObjectMemory::MovesOnItsOwn(ObjectId id) const {
  const LearnedObject* object = Find(id);
  return object != nullptr && object->moves_on_its_own;
}

GraphOfViews ObjectMemory::WholeGraph(const LearnedObject& object) const {
  GraphOfViews whole;
  for (ModelId m : object.models) {
    if (auto graph = graphs_.find(m); graph != graphs_.end()) whole = Union(whole, graph->second);
  }
  return whole;
}

std::vector<ObjectMemory::GoneCandidate> ObjectMemory::AppearedSince(const LearnedObject& gone, double since) const {
  const GraphOfViews whole = WholeGraph(gone);
  std::vector<GoneCandidate> appeared;
  if (whole.size() == 0) return appeared;
  for (const auto& [other, shared] : index_.Shared(whole)) {
    const LearnedObject* candidate = Find(other);
    // One that existed while `gone` was still in its place is another thing.
    if (candidate == nullptr || candidate->id == gone.id || candidate->created_at <= since ||
        candidate->moves_on_its_own) {
      continue;
    }
    if (!candidate->label.empty() && !gone.label.empty() && candidate->label != gone.label) continue;
    const double likeness = static_cast<double>(shared) /
                            std::sqrt(static_cast<double>(whole.size()) * static_cast<double>(index_.Size(other)));
    appeared.push_back({candidate->id, likeness, candidate->created_at});
  }
  std::sort(appeared.begin(), appeared.end(), [](const GoneCandidate& x, const GoneCandidate& y) {
    return x.likeness != y.likeness ? x.likeness > y.likeness : x.object < y.object;
  });
  return appeared;
}

std::vector<ObjectMemory::GoneCandidate> ObjectMemory::WhereGoneMayBe(ObjectId id, std::size_t limit) const {
  const LearnedObject* object = Find(id);
  if (object == nullptr || !object->last || !Missing(object->id)) return {};
  // Since it was last known there: seen, or a scan returned from its place (until a restart).
  double since = object->last->seen_at;
  if (auto watch = watched_.find(object->id); watch != watched_.end()) since = std::max(since, watch->second.last_there);
  std::vector<GoneCandidate> candidates = AppearedSince(*object, since);
  if (candidates.size() > limit) candidates.resize(limit);
  return candidates;
}

std::vector<ObjectMemory::Match> ObjectMemory::AlikeOthers(ObjectId id, std::size_t limit) const {
  const LearnedObject* object = Find(id);
  if (object == nullptr) return {};
  std::vector<Match> alike;
  for (const Match& match : Recognise(WholeGraph(*object), std::numeric_limits<std::size_t>::max())) {
    const LearnedObject* other = Find(match.object);
    if (other == nullptr || other->id == object->id || other->moves_on_its_own) continue;
    if (alike.size() < limit) alike.push_back(match);
  }
  return alike;
}

std::vector<ObjectMemory::Candidate> ObjectMemory::Candidates(const std::vector<Match>& before,
                                                              const Where& where) const {
  const std::optional<Eigen::Vector2d> seen_at = SeenAt(where);
  std::vector<Candidate> candidates;
  for (const Match& match : before) {
    if (candidates.size() >= options_.reported_candidates) break;
    const LearnedObject* object = Find(match.object);
    if (object == nullptr) continue;
    candidates.push_back({match.object, match.likeness, match.colour_likeness, SeenWhereItWas(*object, seen_at)});
  }
  return candidates;
}

bool ObjectMemory::SeenWhereItWas(const LearnedObject& object, const std::optional<Eigen::Vector2d>& seen_at) const {
  return seen_at && !Missing(object.id) && NearUsualPlace(object, *seen_at);
}

bool ObjectMemory::NearUsualPlace(const LearnedObject& object, const Eigen::Vector2d& position) const {
  if (object.last && (object.last->position - position).norm() <= options_.near_distance_m) return true;
  return std::any_of(object.places.begin(), object.places.end(), [&](const UsualPlace& p) {
    return (p.position - position).norm() <= options_.near_distance_m;
  });
}

ObjectId ObjectMemory::NewObject(double now, ObjectId split_from) {
  const ObjectId id = next_id_++;
  LearnedObject& object = objects_[id];
  object.id = id;
  object.created_at = now;
  object.split_from = split_from;
  if (const LearnedObject* from = Find(split_from)) {
    // The part was seen where its object was: it starts from that place, with no
    // sightings of its own.
    object.last = from->last;
    last_places_stale_ = true;
    if (object.last) object.last->object = id;
  }
  dirty_.objects.insert(id);
  return id;
}

void ObjectMemory::Own(Step& step, ModelId model, ObjectId object) {
  const ObjectId previous = OwnerOf(model);
  if (previous == object) return;
  if (previous) Disown(step, model);
  auto graph = graphs_.find(model);
  if (graph == graphs_.end()) {
    if (step.memory == nullptr || !step.memory->HasModel(model)) return;  // nothing to own
    graph = graphs_.emplace(model, step.memory->model(model).graph).first;
  }
  owner_[model] = object;
  objects_.at(object).models.insert(model);
  index_.Add(object, graph->second);
  dirty_.objects.insert(object);
  dirty_.models.insert(model);
}

void ObjectMemory::Disown(Step& step, ModelId model) {
  auto it = owner_.find(model);
  if (it == owner_.end()) return;
  const ObjectId object = it->second;
  objects_.at(object).models.erase(model);
  if (auto graph = graphs_.find(model); graph != graphs_.end()) {
    index_.Remove(object, graph->second);
    graphs_.erase(graph);
  }
  step.shrunk.insert(object);
  dirty_.objects.insert(object);
  dirty_.models.insert(model);
  owner_.erase(it);
}

ObjectId ObjectMemory::MergeObjects(ObjectId a, ObjectId b, double now, std::vector<ObjectEvent>& events) {
  LearnedObject* first = &objects_.at(a);
  LearnedObject* second = &objects_.at(b);
  if (!first->label.empty() && !second->label.empty() && first->label != second->label) return 0;
  if (HeldApart(a, b)) return 0;
  // The labelled one is kept, else the older.
  const bool second_wins = (first->label.empty() && !second->label.empty()) ||
                           (first->label.empty() == second->label.empty() &&
                            std::make_pair(second->created_at, second->id) < std::make_pair(first->created_at, first->id));
  LearnedObject& keeper = second_wins ? *second : *first;
  LearnedObject& gone = second_wins ? *first : *second;
  for (ModelId m : gone.models) {
    owner_[m] = keeper.id;
    keeper.models.insert(m);
    dirty_.models.insert(m);
    if (auto graph = graphs_.find(m); graph != graphs_.end()) {
      index_.Remove(gone.id, graph->second);
      index_.Add(keeper.id, graph->second);
    }
  }
  gone.models.clear();
  keeper.sighting_count += gone.sighting_count;
  const bool moved_there = TakeLastPlace(keeper, gone);
  watched_.erase(gone.id);
  keeper.moves_on_its_own = keeper.moves_on_its_own || gone.moves_on_its_own;
  for (ObjectSighting s : gone.recent) {
    s.object = keeper.id;
    keeper.recent.push_back(s);
  }
  std::stable_sort(keeper.recent.begin(), keeper.recent.end(),
                   [](const ObjectSighting& x, const ObjectSighting& y) { return x.seen_at > y.seen_at; });
  if (keeper.recent.size() > options_.recent_sightings) keeper.recent.resize(options_.recent_sightings);
  MergePlaces(keeper.places, gone.places, options_.places);
  if (!gone.label.empty() && by_label_[gone.label] == gone.id) by_label_[gone.label] = keeper.id;
  gone.recent.clear();
  gone.places.clear();
  gone.merged_into = keeper.id;
  KeepApartAfterMerge(gone.id, keeper.id);
  last_places_stale_ = true;
  dirty_.objects.insert(keeper.id);
  dirty_.objects.insert(gone.id);
  dirty_.moved_history.emplace_back(gone.id, keeper.id);
  events.push_back({ObjectEvent::Kind::kMerged, keeper.id, {gone.id}, now});
  if (moved_there) events.push_back({ObjectEvent::Kind::kMoved, keeper.id, {}, now});
  return keeper.id;
}

bool ObjectMemory::TakeLastPlace(LearnedObject& keeper, const LearnedObject& gone) {
  if (!gone.last || (keeper.last && gone.last->seen_at <= keeper.last->seen_at)) {
    // The keeper's last place stands; the sides the other saw it from there count too.
    if (gone.last && keeper.last &&
        (keeper.last->position - gone.last->position).norm() <= options_.moved_distance_m) {
      keeper.seen_from |= gone.seen_from;
    }
    return false;
  }
  const bool moved = keeper.last && (keeper.last->position - gone.last->position).norm() > options_.moved_distance_m;
  keeper.last = gone.last;
  last_places_stale_ = true;
  keeper.last->object = keeper.id;
  // Where it was last seen is now the other's place, and what scans saw of it too.
  keeper.seen_gone_at = gone.seen_gone_at;
  keeper.seen_from = moved ? gone.seen_from : keeper.seen_from | gone.seen_from;
  watched_.erase(keeper.id);
  if (auto watch = watched_.find(gone.id); watch != watched_.end()) watched_[keeper.id] = watch->second;
  return moved;
}

void ObjectMemory::AddSighting(LearnedObject& object, ObjectSighting sighting, std::vector<ObjectEvent>& events) {
  sighting.object = object.id;
  watched_.erase(object.id);  // seen again: wherever it is now, it is there
  object.seen_gone_at = 0.0;
  if (object.last && (object.last->position - sighting.position).norm() > options_.moved_distance_m) {
    sighting.moved = true;
    events.push_back({ObjectEvent::Kind::kMoved, object.id, {}, sighting.seen_at});
  }
  // A thing moved may have been turned: what was seen of it before says nothing of
  // which sides face where now.
  object.seen_from = sighting.moved ? sighting.seen_from : object.seen_from | sighting.seen_from;
  object.last = sighting;
  last_places_stale_ = true;
  object.recent.push_front(sighting);
  if (object.recent.size() > options_.recent_sightings) object.recent.pop_back();
  AddToPlaces(object.places, sighting.position, sighting.seen_at, options_.places);
  ++object.sighting_count;
  dirty_.objects.insert(object.id);
  dirty_.sightings.push_back(sighting);
}

void ObjectMemory::ForgetEmpty(const std::set<ObjectId>& candidates, double now, std::vector<ObjectEvent>& events) {
  for (ObjectId id : candidates) {
    auto it = objects_.find(id);
    if (it == objects_.end() || !it->second.alive() || !it->second.models.empty() || !it->second.label.empty()) continue;
    objects_.erase(it);
    last_places_stale_ = true;
    watched_.erase(id);
    ForgetApart(id);
    dirty_.objects.erase(id);
    dirty_.forgotten.insert(id);
    events.push_back({ObjectEvent::Kind::kForgotten, id, {}, now});
  }
}

absl::StatusOr<std::string> ObjectMemory::CheckLabel(const std::string& label) const {
  return CheckObjectLabel(label, options_.max_label_length);
}

absl::StatusOr<std::vector<ObjectEvent>> ObjectMemory::Label(ObjectId id, const std::string& label, double now) {
  absl::StatusOr<std::string> name = CheckLabel(label);
  if (!name.ok()) return name.status();
  const LearnedObject* found = Find(id);
  if (found == nullptr) return absl::NotFoundError(absl::StrCat("object ", id, " does not exist (or was forgotten) in this site"));
  LearnedObject& object = objects_.at(found->id);
  std::vector<ObjectEvent> events;
  if (object.label == *name) return events;
  if (!object.label.empty()) by_label_.erase(object.label);
  object.label = *name;
  object.labelled_at = now;
  dirty_.objects.insert(object.id);
  events.push_back({ObjectEvent::Kind::kLabelled, object.id, {}, now});
  if (name->empty()) return events;
  ObjectId keeper = object.id;
  if (auto same = by_label_.find(*name); same != by_label_.end() && same->second != object.id) {
    // The person's word goes first: what refining or an earlier answer held apart, one
    // name joins (with the same name they cannot be refused).
    ReleaseApart(object.id, same->second);
    keeper = MergeObjects(object.id, same->second, now, events);
  }
  by_label_[*name] = keeper;
  return events;
}

const LearnedObject* ObjectMemory::Find(ObjectId id) const {
  // Follow the lineage; a chain cannot loop, since a merge always points at a live object.
  for (auto it = objects_.find(id); it != objects_.end(); it = objects_.find(it->second.merged_into)) {
    if (it->second.alive()) return &it->second;
  }
  return nullptr;
}

const LearnedObject* ObjectMemory::FindByLabel(const std::string& label) const {
  auto it = by_label_.find(label);
  return it == by_label_.end() ? nullptr : Find(it->second);
}

ObjectId ObjectMemory::OwnerOf(ModelId model) const {
  auto it = owner_.find(model);
  return it == owner_.end() ? 0 : it->second;
}

std::string ObjectMemory::ClassOf(ModelId model) const {
  const ObjectId o = OwnerOf(model);
  return o ? objects_.at(o).label : std::string();
}

void ObjectMemory::RebuildIndex(const ClusterMemory& memory) {
  index_ = ObjectIndex{};
  graphs_.clear();
  std::vector<ModelId> gone;
  for (const auto& [model, object] : owner_) {
    if (!memory.HasModel(model)) {
      gone.push_back(model);
      continue;
    }
    graphs_.emplace(model, memory.model(model).graph);
    index_.Add(object, memory.model(model).graph);
  }
  // Objects this leaves without models are kept: a restart forgets no object.
  Step step;
  for (ModelId m : gone) Disown(step, m);
}

absl::Status ObjectMemory::Restore(LearnedObject object) {
  if (object.id == 0 || objects_.contains(object.id)) {
    return absl::DataLossError(absl::StrCat("object ", object.id, " restored twice or with id 0"));
  }
  for (ModelId m : object.models) {
    if (!object.alive()) return absl::DataLossError(absl::StrCat("merged object ", object.id, " owns models"));
    if (!owner_.emplace(m, object.id).second) {
      return absl::DataLossError(absl::StrCat("model ", m, " belongs to two objects"));
    }
  }
  if (object.alive() && !object.label.empty()) by_label_[object.label] = object.id;
  next_id_ = std::max(next_id_, object.id + 1);
  const ObjectId id = object.id;
  objects_.emplace(id, std::move(object));
  last_places_stale_ = true;
  return absl::OkStatus();
}

}  // namespace semap
