#ifndef SEMAP_CORE_MEMORY_OBJECT_MEMORY_H_
#define SEMAP_CORE_MEMORY_OBJECT_MEMORY_H_

#include <cstddef>
#include <map>
#include <utility>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/learning/classifier.h"
#include "core/learning/cluster_memory.h"
#include "core/memory/absence.h"
#include "core/memory/join_policy.h"
#include "core/memory/object.h"
#include "core/memory/object_index.h"
#include "core/memory/people_counts.h"
#include "core/memory/places.h"

namespace semap {

// The objects people and planners use, kept apart from the learner's clusters.
//
// How an object relates to clusters: an object owns models, and so normally one or more
// whole clusters. Graph clustering caps clusters at a few models (thesis 6.3.3) and cuts
// the ones that grow past it, so an object seen thirty times lies in several clusters:
// a cut for size is the learner managing its memory, not evidence of two objects, and
// both parts stay in the object.
//
// The rule every learning step is applied by (objects.proto documents it for clients):
// - a new observation joins the object seen where it was (last or usually), and not seen
//   gone from there since, that it is most like, if a little alike (most things stay
//   where they were); one clearly alike elsewhere beats it (objects are moved into each
//   other's places); failing that, of the objects seen gone from their places (absence.h),
//   the most alike if clearly alike for one that is gone, or if it is the most alike of
//   all and far ahead of the next (gone_ahead_*); failing that, the object of the
//   model the learner linked it to most strongly (if the link is at least
//   `join_min_similarity`); failing that, it becomes a new object (NEW);
// - an object seen gone from its place merges with the object most like it among those
//   that first appeared while it was no longer known to be there, if as alike as one that
//   is gone must be, or far ahead of the next that appeared: the robot saw it in its new
//   place before it saw the old one empty (MERGED, the older id kept, and MOVED);
// - a cluster whose models belong to one object stays in it: an object keeps its id where
//   most of its models go, and a cut for size keeps both parts;
// - a cluster holding models of several objects linked at least `merge_min_similarity`
//   merges them: the labelled (else the older) id is kept, the other is merged into it
//   and remembered as such;
// - a part the learner separates from its object by losing its links (not by a cut for
//   size) is recognised as a new observation is, and becomes a new object (SPLIT) if it
//   matches none;
// - an object left with no models and no name is forgotten (the learner forgot its
//   observations); a named one is kept. Nothing a user gave is deleted by re-clustering.
class ObjectMemory {
 public:
  // Which part of the rule above chose the object (core/memory/join_policy.h).
  using JoinRule = semap::JoinRule;
  static const char* JoinRuleName(JoinRule rule) { return semap::JoinRuleName(rule); }

  struct Options {
    double moved_distance_m = 0.5;  // a sighting farther than this from the last one: moved
    PlaceOptions places;
    PeopleCountOptions people;  // sightings of things that move on their own, per square and hour
    std::size_t recent_sightings = 50;  // kept per object for GetObject, newest first
    // Recognition of a new observation against whole objects by likeness (shared words
    // and word pairs over the geometric mean of the observation's and the object's sizes,
    // a cosine). Inclusion alone (thesis 6.2) would favour the objects that hold the most
    // words: a walking person's model holds some of everything. Chosen by measurement on
    // the days scenario (docs/results.md, 5 seeds of 8 days): where an object was last or
    // usually seen (within near_distance_m), a little likeness (0.05) is evidence; away
    // from its places, laser views of one object and of another reached every likeness
    // up to 0.35 about equally often (and none reached 0.4), so only a likeness no
    // laser view of another thing reached joins an object elsewhere. Joining a wrong
    // object cannot be undone; a duplicate can (name both alike and they merge).
    // The join policy's bars (join_policy.h): join_likeness 0.5, join_likeness_near 0.05,
    // and for objects seen gone join_likeness_missing and gone_ahead_* below.
    JoinOptions join;
    double near_distance_m = 0.75;
    // Two objects whose models the learner put in one cluster merge when linked at
    // least this strongly; weaker links are often passing (a similarity edge needs only
    // 0.01), and a merge cannot be undone.
    double merge_min_similarity = 0.5;
    // When an object counts as gone from its place (absence), and the likeness a new
    // thing needs to be taken for an object that is gone (join.join_likeness_missing). Being one of the few objects that left
    // their places narrows what a new thing can be, but on the days scenario the laser's
    // likeness did not tell among them either: at 0.1, 31 of 71 such joins and 16 of 52
    // such merges were right. So it is as high as join_likeness; a site whose views tell
    // objects apart (the camera's colour) may lower it.
    // But where the choice is obvious (join.gone_ahead_*) it is made relative to the
    // alternatives: an object seen gone that a new thing is most like, at least
    // gone_ahead_likeness and gone_ahead_ratio times as alike as the next candidate, is
    // taken for it (a box carried 3 m and turned is 0.45 alike its object, 0.13 the bin's;
    // the same box seen whole in one place scores 0.43 to 0.61 with itself). The same when
    // a thing is found gone and one appeared since: among those that appeared, the most
    // alike, so far ahead of the next. At 0.25 and twice as alike the house's days (5
    // seeds, 8 days each) made two such joins, 0.26 against 0.11 and 0.31 against 0.14,
    // both wrong, and a few wrong merges (docs/results.md); three times refuses those.
    AbsenceOptions absence;
    // A new model the learner put in an object's cluster joins that object only if its
    // strongest link to the object's models is at least this (the learner's edge weight).
    // 0: it always does, and a third of the objects then held observations of several
    // things (the learner links views that share a single word); at 0.1, 8 of 36 of the
    // joins this rule made on the days scenario were right. At 0.5 it joins only where
    // the link would merge two objects.
    double join_min_similarity = 0.5;
    std::size_t max_label_length = 128;
    std::size_t reported_candidates = 5;  // StepResult::candidates
  };

  // Where and when an observation was made, for its sighting.
  struct Where {
    bool known = false;  // false: no position (nothing is booked as a sighting)
    bool moving = false;  // the track moved on its own (a person): its place says little
    ViewSectors seen_from = 0;  // the sides its views were taken from (view_coverage.h)
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    Standing standing;  // its heights and support, where a camera saw it
    std::string session_id;
    uint64_t track_id = 0;
    double robot_time = 0.0;
    double now = 0.0;  // server clock
  };

  // An object-level recognition: the objects whose clusters share most of a graph.
  struct Match {
    ObjectId object = 0;
    double inclusion = 0.0;  // shared / |g|: how much of the observation the object holds
    double likeness = 0.0;   // shared / sqrt(|g| |object|)
    // The same over colour-opponent words alone (the camera's; 0 when either has none):
    // colour is what a thing shows from every side, where the laser's outline changes.
    double colour_likeness = 0.0;
  };

  // One of the objects an observation looked most like, for clients to see the choice.
  struct Candidate {
    ObjectId object = 0;
    double likeness = 0.0;
    double colour_likeness = 0.0;
    bool where_it_was = false;  // seen where the object was, and it was not seen gone
  };

  struct StepResult {
    ObjectId object = 0;  // the object the observation ended in (0: none)
    JoinRule rule = JoinRule::kNone;  // how it was chosen
    double score = 0.0;   // its recognition score before learning
    ObjectId recognised = 0;  // the object it looked most like before learning
    std::vector<Candidate> candidates;  // the most alike before learning, best first
    std::optional<ObjectSighting> sighting;
    std::vector<ObjectEvent> events;
  };

  explicit ObjectMemory(const Options& options) : options_(options), people_(options.people) {}

  // The live objects most like g, best first (at most `limit`).
  std::vector<Match> Recognise(const GraphOfViews& g, std::size_t limit = 8) const;

  // Applies one learning step. `before` is Recognise of the candidate before it was
  // learned; `memory` the learner's memory after the step.
  StepResult Apply(const LearnResult& learned, const std::vector<Match>& before, const ClusterMemory& memory,
                   const Where& where);

  // What a scan showed of the place where the object was last seen (LookAtPlace). After
  // absence.scans_to_miss scans in a row saw through it, the object counts as gone, and is
  // reunited with a thing that appeared since, if one is alike (MERGED events). A return
  // from the place starts the count again; once gone, only a sighting brings it back.
  std::vector<ObjectEvent> LookedAtPlace(ObjectId id, PlaceLook look, double now);
  // LookAtPlace for every live object last seen within absence.max_distance_m of the
  // robot, and LookedAtPlace with what the scan showed.
  std::vector<ObjectEvent> LookAround(const LaserScan& scan, const Pose2& map_from_robot, double now);
  // Whether the live object has been seen to be gone from its last place since.
  bool Missing(ObjectId id) const;
  // Where a thing seen gone may be now, for a searcher to look in order: the live objects
  // that first appeared after it was last known in its place (seen there, or a scan
  // returned from it; after a restart, seen there), so that none can be another thing that
  // was there all along, most alike first, at most `limit`. Things that move on their own
  // and objects of another name are left out. Empty unless Missing(id).
  struct GoneCandidate {
    ObjectId object = 0;
    double likeness = 0.0;  // of the candidate with the gone object's whole model
    double appeared_at = 0.0;  // server clock: when the candidate was first learned
  };
  std::vector<GoneCandidate> WhereGoneMayBe(ObjectId id, std::size_t limit) const;
  // The other live objects most like this one's whole model, best first (at most
  // `limit`), things that move on their own left out: what it may be a duplicate of.
  std::vector<Match> AlikeOthers(ObjectId id, std::size_t limit) const;
  // Whether the object's track moved on its own (LearnedObject::moves_on_its_own).
  bool MovesOnItsOwn(ObjectId id) const;
  // Every live object's last place, flat: what ObjectsNear and LookAround (every scan)
  // walk, for walking the objects' map costs 25 times as much at 10^4 objects.
  const std::vector<std::pair<ObjectId, Eigen::Vector2d>>& LastPlaces() const;

  // Names an object, renames it, or removes its name (empty). A name another object
  // already has merges the two (MERGED): the user says they are one, even where refining
  // or an earlier answer held them apart. INVALID_ARGUMENT
  // for a bad name, NOT_FOUND for an unknown object.
  absl::StatusOr<std::vector<ObjectEvent>> Label(ObjectId id, const std::string& label, double now);
  // The name as it would be stored (trimmed), or INVALID_ARGUMENT saying what is wrong.
  absl::StatusOr<std::string> CheckLabel(const std::string& label) const;

  // The live object an id names now, following merges; null if unknown or forgotten.
  const LearnedObject* Find(ObjectId id) const;
  const std::map<ObjectId, LearnedObject>& objects() const { return objects_; }
  // The live object with this name (CheckLabel's form), or null.
  const LearnedObject* FindByLabel(const std::string& label) const;
  ObjectId OwnerOf(ModelId model) const;
  // A model's class for the learner's name constraints: its object's label.
  std::string ClassOf(ModelId model) const;
  const Options& options() const { return options_; }

  // Refining with hindsight (core/memory/refinement.h), in object_memory_refine.cc.
  // Whether two live objects were found to be two things (seen in two places at once):
  // they never merge, and the learner never links their models.
  bool HeldApart(ObjectId a, ObjectId b) const;
  void HoldApart(ObjectId a, ObjectId b);
  void ReleaseApart(ObjectId a, ObjectId b);
  const std::set<std::pair<ObjectId, ObjectId>>& held_apart() const { return apart_; }
  // Moves `models` (owned by `from`) to a new object split from it and held apart from it
  // (SPLIT). `moved` are the sightings of the observations that go, `kept` those that
  // stay (each oldest first): the two objects' last places, usual places and recent
  // sightings are made again from them. Returns the new object.
  ObjectId SplitOff(ObjectId from, const std::set<ModelId>& models, const std::vector<ObjectSighting>& moved,
                    const std::vector<ObjectSighting>& kept, double now, std::vector<ObjectEvent>& events);
  // A model the learner took apart (GraphClusterer::SplitModel): its owner gives it up,
  // and each of `owned_by`'s models (in `memory`) goes to the object beside it.
  void ReplaceModel(ModelId old, const std::vector<std::pair<ModelId, ObjectId>>& owned_by,
                    const ClusterMemory& memory);
  // Merges two live objects by the rule (MergeObjects); 0 when they may not be merged.
  ObjectId Merge(ObjectId a, ObjectId b, double now, std::vector<ObjectEvent>& events);
  // Restoring from storage.
  void RestoreHeldApart(ObjectId a, ObjectId b) { apart_.insert(std::minmax(a, b)); }

  // How many things that move on their own were seen where and when (item 5): every
  // learned track that moved on its own counts, whatever object it went to.
  const PeopleCounts& people() const { return people_; }
  void RestorePeople(const PeopleCount& count) { people_.Restore(count); }

  // What changed since storage last caught up.
  struct Dirty {
    std::set<ObjectId> objects;                           // rewrite these rows (and places)
    std::set<ObjectId> forgotten;                         // delete these
    std::set<ModelId> models;                             // ownership changed or gone
    std::vector<ObjectSighting> sightings;                // new
    std::vector<std::pair<ObjectId, ObjectId>> moved_history;  // sightings of first now belong to second
    // Sightings of one track now belong to another object (a split): applied before
    // moved_history, which may move them on.
    struct TrackMove {
      std::string session_id;
      uint64_t track_id = 0;
      ObjectId to = 0;
    };
    std::vector<TrackMove> moved_tracks;
    bool apart = false;   // the pairs held apart changed
    bool people = false;  // people().Changed() or dropped() hold something
    bool empty() const {
      return objects.empty() && forgotten.empty() && models.empty() && sightings.empty() && moved_history.empty() &&
             moved_tracks.empty() && !apart && !people;
    }
  };
  const Dirty& dirty() const { return dirty_; }
  void ClearDirty() {
    dirty_ = Dirty{};
    people_.ClearDirty();
  }

  // Restoring from storage: the objects, then the index of what their models hold, from
  // the learner's memory (models it no longer has are dropped from their objects).
  absl::Status Restore(LearnedObject object);
  void RebuildIndex(const ClusterMemory& memory);

  // What must hold after every step (object_memory_invariants.cc): every model owned by
  // one live object and held by the learner's `memory`, lineage without loops, names
  // unique and found by FindByLabel, and the index equal to one rebuilt from the models.
  // OK, or INTERNAL naming the first thing broken.
  absl::Status CheckInvariants(const ClusterMemory& memory) const;
  void RestoreNextId(ObjectId next) { next_id_ = std::max(next_id_, next); }
  ObjectId next_id() const { return next_id_; }

 private:
  // One learning step's state, made by Apply and passed to its parts: nothing of a step
  // outlives it.
  struct Step {
    const ClusterMemory* memory = nullptr;  // the learner's after the step (null: none)
    // The step's new model (0: it kept none), and the rule that gave it an object.
    ModelId candidate = 0;
    JoinRule candidate_rule = JoinRule::kNone;
    std::set<ObjectId> shrunk;  // objects that lost models in the step
    std::vector<ObjectEvent> events;
  };
  ObjectId NewObject(double now, ObjectId split_from);
  // Gives a model (in the step's memory) to an object; takes it from its previous one.
  void Own(Step& step, ModelId model, ObjectId object);
  void Disown(Step& step, ModelId model);
  void FollowMerges(Step& step, const LearnResult& learned, std::vector<std::pair<ObjectId, ObjectId>>& linked);
  // Models of a cluster that no object's model claims, to be recognised.
  struct Orphan {
    ClusterId cluster = 0;
    ObjectId left = 0;  // the object a separated part came from
    std::set<ModelId> models;
  };
  // Merges the objects a cluster links strongly, gives each new model the object of the
  // model it is most alike, and lists what is left as orphans.
  void SettleCluster(Step& step, ClusterId cluster, bool separated, double now, std::vector<Orphan>& orphans);
  // An orphan joins the object it is recognised as, else becomes one (NEW, or SPLIT).
  void ResolveOrphan(Step& step, const Orphan& orphan, const std::vector<Match>& before, const Where& where);
  // The join policy's decision over the matches (join_policy.h). `moving`: the
  // observation is of a thing that moved while tracked.
  JoinDecision Decide(const std::vector<Match>& matches, const std::optional<Eigen::Vector2d>& seen_at,
                      bool moving) const;
  bool NearUsualPlace(const LearnedObject& object, const Eigen::Vector2d& position) const;
  // Seen (at `seen_at`) where the object was last or usually seen, and not seen gone.
  bool SeenWhereItWas(const LearnedObject& object, const std::optional<Eigen::Vector2d>& seen_at) const;
  std::vector<Candidate> Candidates(const std::vector<Match>& before, const Where& where) const;
  // Merges two live objects by the rule (labelled, else older, is kept); returns the id
  // kept, or 0 when they have different names and so may not merge.
  ObjectId MergeObjects(ObjectId a, ObjectId b, double now, std::vector<ObjectEvent>& events);
  // In a merge: if `gone` was seen after `keeper`, its last place (and what scans saw of
  // it) becomes the keeper's; returns whether that moved the keeper's last place farther
  // than moved_distance_m (for a watcher, the kept object moved there).
  bool TakeLastPlace(LearnedObject& keeper, const LearnedObject& gone);
  void AddSighting(LearnedObject& object, ObjectSighting sighting, std::vector<ObjectEvent>& events);
  void ForgetEmpty(const std::set<ObjectId>& candidates, double now, std::vector<ObjectEvent>& events);
  // The live objects that first appeared after `since` and could be `gone` (see
  // WhereGoneMayBe), most alike first.
  std::vector<GoneCandidate> AppearedSince(const LearnedObject& gone, double since) const;
  // The union of the object's models' graphs: what it has shown of itself.
  GraphOfViews WholeGraph(const LearnedObject& object) const;

  Options options_;
  std::map<ObjectId, LearnedObject> objects_;  // live and merged-away (lineage)
  std::map<ModelId, ObjectId> owner_;
  std::map<std::string, ObjectId> by_label_;   // live labelled objects
  ObjectId next_id_ = 1;
  Dirty dirty_;
  // What scans showed of each object's last place since it was seen there, until it is
  // counted gone (LearnedObject::seen_gone_at, which is stored). Not stored: after a
  // restart the count starts again.
  struct PlaceWatch {
    int seen_through = 0;     // scans in a row that saw through it
    double last_there = 0.0;  // server clock of the last scan that returned from it
  };
  std::map<ObjectId, PlaceWatch> watched_;
  // LastPlaces, rebuilt on the next call after anything changed a last place or which
  // objects are live.
  mutable std::vector<std::pair<ObjectId, Eigen::Vector2d>> last_places_;
  mutable bool last_places_stale_ = true;
  ObjectIndex index_;
  std::map<ModelId, GraphOfViews> graphs_;  // of the owned models, to take them out of the index
  std::set<std::pair<ObjectId, ObjectId>> apart_;  // live ids, smaller first
  PeopleCounts people_;
  // Gives an owned model to another object, its graph moving in the index.
  void Transfer(ModelId model, ObjectId to);
  // What was held apart from `gone` is held apart from the object it merged into.
  void KeepApartAfterMerge(ObjectId gone, ObjectId keeper);
  // An object's last place, usual places, recent sightings and sides seen, made again
  // from its sightings (oldest first).
  void RemakeHistory(LearnedObject& object, const std::vector<ObjectSighting>& seen);
  // Forgets the pairs held apart that name a forgotten object.
  void ForgetApart(ObjectId forgotten);
};

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_OBJECT_MEMORY_H_
