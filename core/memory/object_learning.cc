#include "core/memory/object_learning.h"

#include <limits>

namespace semap {

ObjectLearning::ObjectLearning(const Options& options) : learner_(options.learner), objects_(options.objects) {
  // Names are constraints: the learner never links models of differently named objects.
  learner_.SetModelClasses([this](ModelId m) { return objects_.ClassOf(m); });
}

ObjectLearning::Learned ObjectLearning::Learn(const Observation& observation, const ObjectMemory::Where& where) {
  // Every object sharing a word: the object memory looks among them for the ones seen
  // where the observation was, however little alike.
  const std::vector<ObjectMemory::Match> before =
      objects_.Recognise(observation.graph, std::numeric_limits<std::size_t>::max());
  Learned step;
  step.learned = learner_.Learn(observation);
  step.object = objects_.Apply(step.learned, before, learner_.memory(), where);
  return step;
}

absl::StatusOr<std::vector<ObjectEvent>> ObjectLearning::Label(ObjectId id, const std::string& label, double now) {
  absl::StatusOr<std::vector<ObjectEvent>> events = objects_.Label(id, label, now);
  if (!events.ok() || label.empty()) return events;
  // A cluster the learner had made across objects that now have different names is cut
  // between them: two names never share a cluster.
  const LearnResult separated = learner_.SeparateClasses();
  if (separated.changes.clusters.empty()) return events;
  ObjectMemory::Where nowhere;
  nowhere.now = now;
  const ObjectMemory::StepResult applied = objects_.Apply(separated, {}, learner_.memory(), nowhere);
  events->insert(events->end(), applied.events.begin(), applied.events.end());
  learner_changed_ = true;
  return events;
}

}  // namespace semap
