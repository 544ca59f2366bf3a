// Asking (core/memory/questions.h): the questions a person's answer settles, and the
// answers as constraints that learning and refining both obey, transitively.

#include "core/memory/questions.h"

#include <gtest/gtest.h>

#include "core/memory/object_learning.h"
#include "tests/support/learning_days.h"

namespace semap {
namespace {

using ::semap::testing::Words;

// A learning run, and the questions it leaves.
struct Days : ::semap::testing::LearningDays {
  using LearningDays::LearningDays;
  std::vector<Question> Asked(std::size_t limit = 10) const { return ListQuestions(learning, limit, {}); }
};

const Eigen::Vector2d kA{0, 0}, kB{5, 0}, kC{0, 6};

// Two things left their places and one appeared as alike both: refinement cannot choose,
// so the person is asked, about the most alike pair.
struct TwoGoneOneAppeared : Days {
  explicit TwoGoneOneAppeared(const ObjectLearning::Options& options = {}) : Days(options) {
    box = See("day1", Words(0, 20), kA);
    crate = See("day1", Union(Words(10, 20), Words(600, 615)), kC);
    See("day1", Words(0, 20), kA);
    SeeGone(box);
    SeeGone(crate);
    appeared = See("day2", Union(Words(12, 20), Words(500, 515)), kB);
    See("day3", Union(Words(12, 20), Words(500, 515)), kB);
  }
  ObjectId box = 0, crate = 0, appeared = 0;
};

TEST(Questions, AThingThatAppearedWhereTwoLeftIsAskedAboutOnceWithTheMostAlike) {
  TwoGoneOneAppeared run;
  ASSERT_EQ(run.learning.Refine(run.now).merges, 0u) << "refinement alone cannot choose";
  const std::vector<Question> asked = run.Asked();
  std::vector<const Question*> same;
  for (const Question& q : asked) {
    if (q.kind == QuestionKind::kSameThing) same.push_back(&q);
  }
  ASSERT_EQ(same.size(), 1u) << "one question about an object at a time";
  EXPECT_EQ(same[0]->object, run.appeared);
  EXPECT_EQ(same[0]->other, run.box) << "the most alike of the two";
  EXPECT_EQ(same[0]->id, "same:" + std::to_string(run.box) + ":" + std::to_string(run.appeared));
  EXPECT_FALSE(same[0]->why.empty());
  EXPECT_GT(same[0]->settles, 0.0);
}

TEST(Questions, SameMergesAndTheQuestionIsNotAskedAgain) {
  TwoGoneOneAppeared run;
  const std::string id = "same:" + std::to_string(run.box) + ":" + std::to_string(run.appeared);
  absl::StatusOr<std::vector<ObjectEvent>> answered = run.learning.Answer(id, "same", run.now);
  ASSERT_TRUE(answered.ok()) << answered.status();
  ASSERT_FALSE(answered->empty());
  EXPECT_EQ(answered->front().kind, ObjectEvent::Kind::kMerged);
  EXPECT_EQ(run.learning.objects().Find(run.appeared)->id, run.box) << "the older id is kept";
  EXPECT_NEAR((run.learning.objects().Find(run.box)->last->position - kB).norm(), 0.0, 1e-9);
  for (const Question& q : run.Asked()) EXPECT_NE(q.id, id);
  EXPECT_EQ(run.learning.Answer(id, "same", run.now).status().code(), absl::StatusCode::kFailedPrecondition)
      << "one object already";
  EXPECT_TRUE(run.learning.CheckInvariants().ok());
}

// "Different" holds for good, and through merges: what one of them becomes part of is
// still not the other.
TEST(Questions, DifferentHoldsThemApartThroughMergesForLearningAndRefining) {
  TwoGoneOneAppeared run;
  const std::string id = "same:" + std::to_string(run.box) + ":" + std::to_string(run.appeared);
  ASSERT_TRUE(run.learning.Answer(id, "different", run.now).ok());
  EXPECT_TRUE(run.learning.objects().HeldApart(run.box, run.appeared));
  for (const Question& q : run.Asked()) EXPECT_NE(q.id, id) << "answered";
  // The appeared thing is then said to be the crate: the box stays apart from the crate.
  const std::string crate_id = "same:" + std::to_string(run.crate) + ":" + std::to_string(run.appeared);
  ASSERT_TRUE(run.learning.Answer(crate_id, "same", run.now).ok());
  EXPECT_TRUE(run.learning.objects().HeldApart(run.box, run.crate));
  EXPECT_NE(run.learning.objects().Find(run.box), run.learning.objects().Find(run.crate));
  EXPECT_TRUE(run.learning.CheckInvariants().ok());
  // A refinement eager to join anything joins the box with what appeared, unless told.
  ObjectLearning::Options eager;
  eager.refine.join_likeness = 0.01;
  eager.refine.join_ratio = 1.0;
  TwoGoneOneAppeared untold(eager), told(eager);
  EXPECT_EQ(untold.learning.Refine(untold.now).merges, 1u);
  EXPECT_EQ(untold.learning.objects().Find(untold.appeared)->id, untold.box);
  ASSERT_TRUE(told.learning.Answer("same:" + std::to_string(told.box) + ":" + std::to_string(told.appeared),
                                   "different", told.now).ok());
  told.learning.Refine(told.now);
  EXPECT_NE(told.learning.objects().Find(told.appeared)->id, told.box);
}

// A name is the person's last word: two objects held apart (by an answer, or by refining)
// that are then given one name are one object.
TEST(Questions, OneNameForTwoObjectsHeldApartJoinsThem) {
  TwoGoneOneAppeared run;
  ASSERT_TRUE(run.learning.Answer("same:" + std::to_string(run.box) + ":" + std::to_string(run.appeared), "different",
                                  run.now).ok());
  ASSERT_TRUE(run.learning.Answer("name:" + std::to_string(run.box), "vacuum cleaner", run.now).ok());
  absl::StatusOr<std::vector<ObjectEvent>> named =
      run.learning.Answer("name:" + std::to_string(run.appeared), "vacuum cleaner", run.now);
  ASSERT_TRUE(named.ok()) << named.status();
  EXPECT_EQ(run.learning.objects().Find(run.appeared), run.learning.objects().Find(run.box));
  EXPECT_FALSE(run.learning.objects().HeldApart(run.box, run.appeared));
  // And the name still finds its object, for a third naming too.
  ASSERT_TRUE(run.learning.Answer("name:" + std::to_string(run.crate), "vacuum cleaner", run.now).ok());
  EXPECT_EQ(run.learning.objects().FindByLabel("vacuum cleaner"), run.learning.objects().Find(run.crate));
  EXPECT_TRUE(run.learning.CheckInvariants().ok());
}

TEST(Questions, WhatIsItIsAskedOfThingsSeenOftenAndANameAnotherHasMergesThem) {
  Days run;
  ObjectId chair = 0;
  for (int day = 0; day < 6; ++day) chair = run.See("day" + std::to_string(day), Words(0, 20), kA);
  const ObjectId once = run.See("day6", Words(300, 320), kC);
  bool asked_chair = false, asked_once = false;
  for (const Question& q : run.Asked()) {
    asked_chair = asked_chair || q.id == "name:" + std::to_string(chair);
    asked_once = asked_once || q.object == once;
  }
  EXPECT_TRUE(asked_chair) << "seen six times";
  EXPECT_FALSE(asked_once) << "seen once: not yet worth asking";
  ASSERT_TRUE(run.learning.Answer("name:" + std::to_string(chair), "armchair", run.now).ok());
  EXPECT_EQ(run.learning.objects().Find(chair)->label, "armchair");
  for (const Question& q : run.Asked()) EXPECT_NE(q.object, chair) << "named: not asked again";
  // The person names another object the same: they are one.
  ASSERT_TRUE(run.learning.Answer("name:" + std::to_string(once), "armchair", run.now).ok());
  EXPECT_EQ(run.learning.objects().Find(once), run.learning.objects().Find(chair));
}

TEST(Questions, BadIdsAndAnswersGetClearStatuses) {
  TwoGoneOneAppeared run;
  const std::string same = "same:" + std::to_string(run.box) + ":" + std::to_string(run.appeared);
  EXPECT_EQ(run.learning.Answer("what?", "same", run.now).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(run.learning.Answer("same:1:1", "same", run.now).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(run.learning.Answer("same:1:x", "same", run.now).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(run.learning.Answer("same:999:1", "same", run.now).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(run.learning.Answer(same, "maybe", run.now).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(run.learning.Answer("name:" + std::to_string(run.box), "same", run.now).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(run.learning.Answer("name:" + std::to_string(run.box), "   ", run.now).status().code(),
            absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE(run.learning.Answer("name:" + std::to_string(run.box), "box", run.now).ok());
  ASSERT_TRUE(run.learning.Answer("name:" + std::to_string(run.appeared), "bin", run.now).ok());
  ASSERT_TRUE(run.learning.Answer(same, "different", run.now).ok());
  EXPECT_EQ(run.learning.Answer(same, "same", run.now).status().code(), absl::StatusCode::kFailedPrecondition)
      << "two names";
  EXPECT_TRUE(run.learning.objects().HeldApart(run.box, run.appeared)) << "a refused answer changes nothing";
}

}  // namespace
}  // namespace semap
