#ifndef SEMAP_CORE_MEMORY_OBJECT_LEARNING_H_
#define SEMAP_CORE_MEMORY_OBJECT_LEARNING_H_

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "core/learning/graph_clusterer.h"
#include "core/memory/object_memory.h"
#include "core/memory/refinement.h"

namespace semap {

// The one place an observation is learned: the learner (graph clustering, thesis chapter
// 6) and the object memory that follows it, stepped together. The server's pipeline, the
// evaluations and the tests all learn through it, so that they learn alike.
class ObjectLearning {
 public:
  struct Options {
    GraphClusterer::Options learner;
    ObjectMemory::Options objects;
    RefineOptions refine;
  };

  // What one step made of an observation: the learner's change, and the object it ended in.
  struct Learned {
    LearnResult learned;
    ObjectMemory::StepResult object;
  };

  explicit ObjectLearning(const Options& options);
  // The learner asks this object's memory for names: it must not move.
  ObjectLearning(const ObjectLearning&) = delete;
  ObjectLearning& operator=(const ObjectLearning&) = delete;

  // One learning step (thesis Algorithm 8): the observation recognised against every
  // object it shares a word with, learned, and the object memory following what the
  // learner changed, with the sighting booked where `where` says.
  Learned Learn(Observation observation, const ObjectMemory::Where& where);

  // Names an object (ObjectMemory::Label), and cuts any cluster that now holds two names:
  // names are constraints on the learner.
  absl::StatusOr<std::vector<ObjectEvent>> Label(ObjectId id, const std::string& label, double now);

  // Refines the site's objects with hindsight (refinement.h): splits what was seen in two
  // places at once, joins what moved. Events as a step's are.
  RefineResult Refine(double now);
  // The pairs a refinement weighs for joining, most alike first (refinement.h).
  std::vector<MayBeMoved> MovedThingPairs() const;

  // A person's answer to a question ListQuestions gave (questions.h): "same" or
  // "different" for same:A:B, a name for name:A. INVALID_ARGUMENT for a bad id or answer,
  // NOT_FOUND for objects gone, FAILED_PRECONDITION when the answer cannot apply (already
  // one object; two names). Answers hold from then on, for learning and refining alike.
  absl::StatusOr<std::vector<ObjectEvent>> Answer(const std::string& question_id, const std::string& answer, double now);

  // Whether the learner's memory changed outside a step (a naming) since last asked.
  bool TakeLearnerChanged() { return std::exchange(learner_changed_, false); }

  const GraphClusterer& learner() const { return learner_; }
  const ClusterMemory& learner_memory() const { return learner_.memory(); }
  void RestoreLearner(ClusterMemory memory) { learner_.mutable_memory() = std::move(memory); }
  const ObjectMemory& objects() const { return objects_; }
  ObjectMemory& mutable_objects() { return objects_; }

  // ObjectMemory::CheckInvariants against the learner's memory.
  absl::Status CheckInvariants() const { return objects_.CheckInvariants(learner_.memory()); }

 private:
  // After names or pairs held apart changed: SeparateClasses, the object memory following.
  void SeparateAfterNaming(double now, std::vector<ObjectEvent>& events);
  // Refine's parts (refinement.cc).
  void SplitThings(ObjectId id, double now, RefineResult& result);
  // The parts of each model by the thing they were found to be of: model -> thing -> parts.
  using PartsByThing = std::map<ModelId, std::map<int, std::vector<std::size_t>>>;
  // Models with parts of two things or more are taken apart, each part to its thing's object.
  void TakeApartUnions(const PartsByThing& parts_of, const std::vector<ObjectId>& object_of, RefineResult& result);
  std::size_t JoinMovedThings(double now, RefineResult& result);

  RefineOptions refine_options_;
  GraphClusterer learner_;
  ObjectMemory objects_;
  bool learner_changed_ = false;
};

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_OBJECT_LEARNING_H_
