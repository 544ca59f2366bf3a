// Asking (questions.h): which questions, and ObjectLearning::Answer.

#include "core/memory/questions.h"

#include <algorithm>
#include <charconv>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/memory/object_learning.h"

namespace semap {
namespace {

constexpr char kSame[] = "same", kDifferent[] = "different";

std::string Described(const LearnedObject& o) {
  return o.label.empty() ? absl::StrCat("object ", o.id) : absl::StrCat("object ", o.id, " \"", o.label, "\"");
}

std::vector<Question> SameThingQuestions(const ObjectLearning& learning, const QuestionOptions& options) {
  const ObjectMemory& objects = learning.objects();
  std::vector<Question> asked;
  for (const MayBeMoved& pair : learning.MovedThingPairs()) {
    if (pair.likeness < options.same_min_likeness) break;  // most alike first
    const LearnedObject& before = *objects.Find(pair.before);
    const LearnedObject& after = *objects.Find(pair.after);
    Question q;
    q.id = absl::StrCat("same:", before.id, ":", after.id);
    q.kind = QuestionKind::kSameThing;
    q.object = after.id;
    q.other = before.id;
    q.likeness = pair.likeness;
    q.settles = static_cast<double>(before.sighting_count + after.sighting_count);
    q.why = absl::StrCat("is ", Described(after), " the thing ", Described(before),
                         " was, moved? it appeared after that one left its place, and is ",
                         static_cast<int>(pair.likeness * 100 + 0.5), "% alike");
    asked.push_back(std::move(q));
  }
  return asked;
}

std::vector<Question> WhatIsItQuestions(const ObjectMemory& objects, const QuestionOptions& options) {
  std::vector<Question> asked;
  for (const auto& [id, o] : objects.objects()) {
    if (!o.alive() || !o.label.empty() || o.moves_on_its_own || o.sighting_count < options.min_sightings_to_name) {
      continue;
    }
    Question q;
    q.id = absl::StrCat("name:", id);
    q.kind = QuestionKind::kWhatIsIt;
    q.object = id;
    q.settles = static_cast<double>(o.sighting_count);
    q.why = absl::StrCat("what is object ", id, "? seen ", o.sighting_count, " times, it has no name");
    asked.push_back(std::move(q));
  }
  return asked;
}

ObjectId ParseId(absl::string_view text) {
  ObjectId id = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  return error == std::errc() && end == text.data() + text.size() ? id : 0;
}

}  // namespace

std::vector<Question> ListQuestions(const ObjectLearning& learning, std::size_t limit, const QuestionOptions& options) {
  std::vector<Question> candidates = SameThingQuestions(learning, options);
  for (Question& q : WhatIsItQuestions(learning.objects(), options)) candidates.push_back(std::move(q));
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Question& a, const Question& b) { return a.settles > b.settles; });
  // One question about an object at a time: its answer may settle the others.
  std::vector<Question> asked;
  std::set<ObjectId> asked_about;
  for (Question& q : candidates) {
    if (asked.size() >= limit) break;
    if (asked_about.contains(q.object) || (q.other != 0 && asked_about.contains(q.other))) continue;
    asked_about.insert(q.object);
    if (q.other != 0) asked_about.insert(q.other);
    asked.push_back(std::move(q));
  }
  return asked;
}

absl::StatusOr<QuestionRef> ParseQuestionId(const std::string& id) {
  const std::vector<absl::string_view> parts = absl::StrSplit(id, ':');
  QuestionRef ref;
  if (parts.size() == 3 && parts[0] == "same") {
    ref.kind = QuestionKind::kSameThing;
    ref.other = ParseId(parts[1]);
    ref.object = ParseId(parts[2]);
    if (ref.object != 0 && ref.other != 0 && ref.object != ref.other) return ref;
  } else if (parts.size() == 2 && parts[0] == "name") {
    ref.object = ParseId(parts[1]);
    if (ref.object != 0) return ref;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("question '", id, "' is not one ListQuestions gives (same:ID:ID or name:ID)"));
}

absl::StatusOr<std::vector<ObjectEvent>> ObjectLearning::Answer(const std::string& question_id,
                                                                const std::string& answer, double now) {
  absl::StatusOr<QuestionRef> ref = ParseQuestionId(question_id);
  if (!ref.ok()) return ref.status();
  const LearnedObject* object = objects_.Find(ref->object);
  if (object == nullptr) return absl::NotFoundError(absl::StrCat("object ", ref->object, " does not exist (or was forgotten)"));
  if (ref->kind == QuestionKind::kWhatIsIt) {
    if (answer == kSame || answer == kDifferent) {
      return absl::InvalidArgumentError(absl::StrCat("question ", question_id, " asks for a name, not '", answer, "'"));
    }
    absl::StatusOr<std::string> name = objects_.CheckLabel(answer);
    if (!name.ok()) return name.status();
    if (name->empty()) return absl::InvalidArgumentError(absl::StrCat("question ", question_id, " needs a name"));
    return Label(object->id, *name, now);
  }
  const LearnedObject* other = objects_.Find(ref->other);
  if (other == nullptr) return absl::NotFoundError(absl::StrCat("object ", ref->other, " does not exist (or was forgotten)"));
  if (other == object) {
    return absl::FailedPreconditionError(absl::StrCat("objects ", ref->other, " and ", ref->object, " are one object already"));
  }
  std::vector<ObjectEvent> events;
  if (answer == kDifferent) {
    objects_.HoldApart(object->id, other->id);
    if (learner_.CutForbiddenLinks() > 0) learner_changed_ = true;
    return events;
  }
  if (answer != kSame) {
    return absl::InvalidArgumentError(absl::StrCat("question ", question_id, " takes same or different, not '", answer, "'"));
  }
  if (!object->label.empty() && !other->label.empty() && object->label != other->label) {
    return absl::FailedPreconditionError(absl::StrCat(Described(*other), " and ", Described(*object),
                                                      " have different names; rename one first"));
  }
  // A person's word goes before hindsight: what refining held apart, they may join.
  objects_.ReleaseApart(object->id, other->id);
  objects_.Merge(other->id, object->id, now, events);
  // The merged object may carry a name, or what is held apart, to models it had not: the
  // links they forbid go (only the links, as after a refinement).
  if (learner_.CutForbiddenLinks() > 0) learner_changed_ = true;
  return events;
}

}  // namespace semap
