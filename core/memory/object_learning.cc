#include "core/memory/object_learning.h"

#include <limits>

namespace semap {

ObjectLearning::ObjectLearning(const Options& options)
    : refine_options_(options.refine), learner_(options.learner), objects_(options.objects) {
  // Names are constraints: the learner never links models of differently named objects,
  // nor of objects refinement found to be two things.
  learner_.SetModelClasses([this](ModelId m) { return objects_.ClassOf(m); });
  learner_.SetHeldApart(
      [this](ModelId a, ModelId b) { return objects_.HeldApart(objects_.OwnerOf(a), objects_.OwnerOf(b)); });
}

ObjectLearning::Learned ObjectLearning::Learn(Observation observation, const ObjectMemory::Where& where) {
  // Every object sharing a word: the object memory looks among them for the ones seen
  // where the observation was, however little alike.
  const std::vector<ObjectMemory::Match> before =
      objects_.Recognise(observation.graph, std::numeric_limits<std::size_t>::max());
  // The learner keeps where and when it was made, for refining with hindsight.
  observation.placed = where.known;
  observation.position = where.position;
  observation.learned_at = where.now;
  observation.seen_from = where.seen_from;
  observation.standing = where.standing;
  if (!where.session_id.empty()) {
    observation.session_id = where.session_id;
    observation.track_id = where.track_id;
  }
  Learned step;
  step.learned = learner_.Learn(observation);
  step.object = objects_.Apply(step.learned, before, learner_.memory(), where);
  // Unowned while the learner linked it, the new model may have linked objects held apart
  // (GraphClusterer::SetHeldApart sees owners only): those links go now it has one.
  if (!objects_.held_apart().empty() && step.learned.kept) learner_.CutForbiddenLinksOf({step.learned.kept_as});
  return step;
}

absl::StatusOr<std::vector<ObjectEvent>> ObjectLearning::Label(ObjectId id, const std::string& label, double now) {
  absl::StatusOr<std::vector<ObjectEvent>> events = objects_.Label(id, label, now);
  if (!events.ok() || label.empty()) return events;
  SeparateAfterNaming(now, *events);
  return events;
}

void ObjectLearning::SeparateAfterNaming(double now, std::vector<ObjectEvent>& events) {
  // A cluster the learner had made across objects that now have different names (or are
  // held apart) is cut between them: two names never share a cluster.
  const LearnResult separated = learner_.SeparateClasses();
  if (separated.changes.clusters.empty()) return;
  ObjectMemory::Where nowhere;
  nowhere.now = now;
  const ObjectMemory::StepResult applied = objects_.Apply(separated, {}, learner_.memory(), nowhere);
  events.insert(events.end(), applied.events.begin(), applied.events.end());
  learner_changed_ = true;
}

}  // namespace semap
