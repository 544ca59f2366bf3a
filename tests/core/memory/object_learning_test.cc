// The object-learning unit (core/memory/object_learning.h): one learning step and one
// naming call over the learner and the object memory together, whose invariants hold
// after every step and every naming, and which repeats exactly.

#include "core/memory/object_learning.h"

#include <random>

#include <gtest/gtest.h>

#include "eval/clustering_simulation.h"

namespace semap {
namespace {

GraphOfViews Words(int from, int to) {
  GraphOfViews g;
  for (int i = from; i < to; ++i) g.AddNode({DescriptorType::kTld, i});
  return g;
}

ObjectMemory::Where At(Eigen::Vector2d position, double now) {
  ObjectMemory::Where where;
  where.known = true;
  where.position = position;
  where.now = now;
  where.session_id = "s";
  return where;
}

Observation Of(const GraphOfViews& graph) {
  Observation o;
  o.graph = graph;
  o.length = static_cast<double>(graph.size());
  return o;
}

TEST(ObjectLearning, AStepLearnsTheObservationAndGivesItAnObject) {
  ObjectLearning learning({});
  const ObjectLearning::Learned first = learning.Learn(Of(Words(0, 20)), At({1, 1}, 10));
  ASSERT_NE(first.object.object, 0u);
  EXPECT_TRUE(first.learned.kept);
  EXPECT_EQ(learning.objects().OwnerOf(first.learned.kept_as), first.object.object);
  const ObjectLearning::Learned again = learning.Learn(Of(Words(0, 20)), At({1.1, 1}, 20));
  EXPECT_EQ(again.object.object, first.object.object) << "the same words where it was: the same object";
  EXPECT_TRUE(learning.CheckInvariants().ok());
}

TEST(ObjectLearning, NamingCutsAClusterThatWouldHoldTwoNamesAndSaysTheLearnerChanged) {
  ObjectLearning learning({});
  const ObjectId a = learning.Learn(Of(Words(0, 20)), At({0, 0}, 1)).object.object;
  const ObjectId b = learning.Learn(Of(Words(100, 120)), At({5, 0}, 2)).object.object;
  // A little of each, somewhere else: one cluster holds both objects without merging them.
  learning.Learn(Of(Union(Words(0, 6), Words(100, 106))), At({9, 9}, 3));
  ASSERT_EQ(learning.learner_memory().clusters().size(), 1u);
  ASSERT_TRUE(learning.Label(a, "chair", 4).ok());
  EXPECT_FALSE(learning.TakeLearnerChanged()) << "one name alone cuts nothing";
  ASSERT_TRUE(learning.Label(b, "table", 5).ok());
  EXPECT_TRUE(learning.TakeLearnerChanged());
  EXPECT_FALSE(learning.TakeLearnerChanged()) << "said once";
  for (const auto& [id, cluster] : learning.learner_memory().clusters()) {
    std::set<std::string> names;
    for (ModelId m : cluster.members) {
      if (const std::string name = learning.objects().ClassOf(m); !name.empty()) names.insert(name);
    }
    EXPECT_LE(names.size(), 1u) << "cluster " << id;
  }
  EXPECT_TRUE(learning.CheckInvariants().ok());
  EXPECT_FALSE(learning.Label(999, "bin", 6).ok()) << "an unknown object";
}

// A long run of simulated partial models (thesis 6.4.2's simulation) at places drawn per
// object, with names given now and then, some twice: every step keeps every invariant.
class LongRandomObjectRun : public ::testing::TestWithParam<bool> {};

TEST_P(LongRandomObjectRun, KeepsEveryInvariantAfterEveryStepAndEveryNamingAndRepeatsExactly) {
  eval::ClusteringSimulationOptions simulation;
  simulation.objects = 8;
  simulation.models = 400;
  simulation.seed = 3;
  const std::vector<eval::SimulatedModel> models = eval::SimulateModels(simulation);
  ObjectLearning::Options options;
  if (GetParam()) options.learner = GraphClusterer::Options::Consolidating();
  auto run = [&](ObjectLearning& learning) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    const std::vector<std::string> names = {"chair", "table", "bin", "chair"};
    for (std::size_t i = 0; i < models.size(); ++i) {
      const int object = models[i].object;
      const Eigen::Vector2d place(2.0 * object + jitter(rng), (i / 100) % 2 + jitter(rng));  // moved now and then
      learning.Learn(models[i].observation, At(place, static_cast<double>(i)));
      const absl::Status after_step = learning.CheckInvariants();
      ASSERT_TRUE(after_step.ok()) << "after step " << i + 1 << ": " << after_step;
      if (i % 40 != 39) continue;
      const auto& objects = learning.objects().objects();
      auto pick = objects.begin();
      std::advance(pick, static_cast<long>(rng() % objects.size()));
      const absl::StatusOr<std::vector<ObjectEvent>> named =
          learning.Label(pick->first, names[(i / 40) % names.size()], static_cast<double>(i));
      ASSERT_EQ(named.ok(), learning.objects().Find(pick->first) != nullptr) << named.status();
      const absl::Status after_naming = learning.CheckInvariants();
      ASSERT_TRUE(after_naming.ok()) << "after naming at step " << i + 1 << ": " << after_naming;
    }
  };
  ObjectLearning learning(options), again(options);
  run(learning);
  run(again);
  EXPECT_TRUE(learning.learner_memory() == again.learner_memory());
  ASSERT_EQ(learning.objects().objects().size(), again.objects().objects().size());
  for (const auto& [id, object] : learning.objects().objects()) {
    ASSERT_TRUE(again.objects().objects().contains(id));
    EXPECT_EQ(again.objects().objects().at(id).models, object.models) << "object " << id;
  }
  EXPECT_GT(learning.objects().objects().size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(LiteralAndConsolidating, LongRandomObjectRun, ::testing::Bool(),
                         [](const auto& param_info) { return param_info.param ? "Consolidating" : "Literal"; });

}  // namespace
}  // namespace semap
