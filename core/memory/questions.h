#ifndef SEMAP_CORE_MEMORY_QUESTIONS_H_
#define SEMAP_CORE_MEMORY_QUESTIONS_H_

#include <cstddef>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/memory/object.h"

namespace semap {

class ObjectLearning;

// Asking (thesis 6.5's semi-supervised direction): the few questions a person's answer
// would settle the most, and the answers as constraints on both the on-line step and the
// refinement. Two kinds:
// - same thing: two objects a refinement weighs for joining (one left its place before the
//   other was first seen, never seen apart in one session, alike); it joins the clearest
//   itself when it runs, the rest it cannot decide alone: is 45 the thing 12 was? "same" merges them (MERGED),
//   "different" holds them apart for good (neither learning nor refining joins them, nor
//   any object they become part of: answers hold transitively), a name is no answer;
// - what is it: an unnamed object seen often; the answer is its name, and a name another
//   object has merges the two (the person says they are one).
enum class QuestionKind { kSameThing, kWhatIsIt };

struct Question {
  // "same:A:B" (A the earlier object) or "name:A": what AnswerQuestion takes back. It names
  // live objects; once they merge or are answered, it is no longer asked.
  std::string id;
  QuestionKind kind = QuestionKind::kWhatIsIt;
  ObjectId object = 0;  // same thing: the later object, the one that appeared
  ObjectId other = 0;   // same thing: the earlier one, that left its place
  double likeness = 0.0;  // same thing: of their whole models
  // What the answer settles: the sightings of the objects it decides about (a person's
  // time goes first where a wrong where-is answer would cost the most). Weighing a
  // same-thing question by how likely "same" is (the pair's share of the likeness of the
  // later object's alternatives) asked for names instead, and where-is got worse
  // (docs/results.md).
  double settles = 0.0;
  std::string why;
};

struct QuestionOptions {
  // Less alike than this, two objects are not worth a person's time: the laser's views of
  // one thing and of another in the house are about 0.13 alike.
  double same_min_likeness = 0.1;
  // What-is-it is asked of objects seen at least this often (a thing seen once may be a
  // shadow, and is soon forgotten).
  std::size_t min_sightings_to_name = 5;
};

// The questions whose answers settle the most, most first, at most `limit`.
std::vector<Question> ListQuestions(const ObjectLearning& learning, std::size_t limit, const QuestionOptions& options);

// A question id taken apart; INVALID_ARGUMENT naming what is wrong.
struct QuestionRef {
  QuestionKind kind = QuestionKind::kWhatIsIt;
  ObjectId object = 0, other = 0;
};
absl::StatusOr<QuestionRef> ParseQuestionId(const std::string& id);

}  // namespace semap

#endif  // SEMAP_CORE_MEMORY_QUESTIONS_H_
