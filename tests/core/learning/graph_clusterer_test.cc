// Graph clustering (thesis 6.3.3): the situations of Figures 6.3, 6.4 and 6.5, the special
// cases of Algorithm 5, and Algorithm 8 as a whole.

#include "core/learning/graph_clusterer.h"

#include <map>
#include <string>

#include <gtest/gtest.h>

#include "core/learning/sequential_clusterer.h"
#include "eval/clustering_simulation.h"

namespace semap {
namespace {

// A model of the given words (TLD type), no edges: the similarity of two such models is
// then the overlap of their word sets.
Observation Words(std::initializer_list<std::pair<int, int>> ranges, double length = 1.0) {
  Observation o;
  o.length = length;
  for (const auto& [from, to] : ranges) {
    for (int i = from; i < to; ++i) o.graph.AddNode({DescriptorType::kTld, i});
  }
  return o;
}

std::set<std::set<ModelId>> Partition(const ClusterMemory& memory) {
  std::set<std::set<ModelId>> out;
  for (const auto& [id, c] : memory.clusters()) out.insert(c.members);
  return out;
}

TEST(GraphClusterer, Figure63ANewModelLinksToTwoClustersAndTheWorstEdgeGoes) {
  GraphClusterer::Options options;
  options.max_edges_per_model = 2;  // as in the figure
  GraphClusterer learner(options);
  ClusterMemory& memory = learner.mutable_memory();
  // Cluster 1: models 1 and 3. Cluster 2: model 2 with 4 (weakly) and 5 (strongly).
  const ModelId m1 = memory.AddModel(Words({{0, 10}}));
  const ModelId m2 = memory.AddModel(Words({{30, 40}}));
  const ModelId m3 = memory.AddModel(Words({{0, 8}, {20, 22}}));
  const ModelId m4 = memory.AddModel(Words({{30, 32}, {50, 58}}));
  const ModelId m5 = memory.AddModel(Words({{30, 38}, {60, 62}}));
  memory.SetEdge(m1, m3, 0.667);
  memory.SetEdge(m2, m4, 0.111);
  memory.SetEdge(m2, m5, 0.667);
  memory.Recluster({m1, m2});
  ASSERT_EQ(Partition(memory), (std::set<std::set<ModelId>>{{m1, m3}, {m2, m4, m5}}));
  // Model 8 shares half its words with model 1 and half with model 2.
  const ModelId m8 = memory.AddModel(Words({{0, 5}, {30, 35}}));
  std::set<ModelId> touched;
  ASSERT_TRUE(learner.UpdateSimilarityGraph(m8, {m1, m2}, touched));
  EXPECT_EQ(memory.Edges(m8).size(), 2u);
  EXPECT_TRUE(memory.Edges(m8).contains(m1));
  EXPECT_TRUE(memory.Edges(m8).contains(m2));
  // Model 2 now had three edges, one over the limit: its weakest, to model 4, went.
  EXPECT_FALSE(memory.Edges(m2).contains(m4));
  EXPECT_TRUE(memory.Edges(m2).contains(m5));
  memory.Recluster(touched);
  // The new model binds the two clusters; model 4 is left alone.
  EXPECT_EQ(Partition(memory), (std::set<std::set<ModelId>>{{m1, m2, m3, m5, m8}, {m4}}));
}

TEST(GraphClusterer, Figure64ClusterReductionCutsTheWeakestLinksUntilEveryPartFits) {
  GraphClusterer::Options options;
  options.max_models_per_cluster = 3;  // as in the figure
  GraphClusterer learner(options);
  ClusterMemory& memory = learner.mutable_memory();
  std::map<int, ModelId> m;
  for (int k = 1; k <= 9; ++k) m[k] = memory.AddModel(Words({{k * 100, k * 100 + 5}}));
  memory.RemoveModel(m[6]);
  memory.RemoveModel(m[7]);
  // {2, 8, 1, 9} and {3, 4, 5}, bridged by the weakest link 2 - 3; in the first part the
  // link 2 - 8 is the weakest.
  memory.SetEdge(m[2], m[8], 0.3);
  memory.SetEdge(m[8], m[1], 0.9);
  memory.SetEdge(m[1], m[9], 0.8);
  memory.SetEdge(m[8], m[9], 0.7);
  memory.SetEdge(m[3], m[4], 0.8);
  memory.SetEdge(m[4], m[5], 0.9);
  memory.SetEdge(m[2], m[3], 0.2);
  const std::vector<ClusterId> one = memory.Recluster({m[1]});
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(memory.clusters().at(one[0]).members.size(), 7u);
  learner.ReduceClusters(one);
  EXPECT_FALSE(memory.Edges(m[2]).contains(m[3]));
  EXPECT_FALSE(memory.Edges(m[2]).contains(m[8]));
  EXPECT_TRUE(memory.Edges(m[8]).contains(m[9]));  // nothing more was cut than needed
  EXPECT_EQ(Partition(memory), (std::set<std::set<ModelId>>{{m[1], m[8], m[9]}, {m[2]}, {m[3], m[4], m[5]}}));
  // The biggest part kept the cluster's id: the learned object keeps its name.
  EXPECT_TRUE(memory.clusters().contains(one[0]));
  EXPECT_EQ(memory.clusters().at(one[0]).members.size(), 3u);
}

TEST(GraphClusterer, Figure65SingletonReductionDropsTheShortestObservation) {
  GraphClusterer::Options options;
  options.max_singletons = 1;  // as in the figure
  GraphClusterer learner(options);
  ClusterMemory& memory = learner.mutable_memory();
  const ModelId m1 = memory.AddModel(Words({{0, 5}}, 3.0));
  const ModelId m2 = memory.AddModel(Words({{10, 15}}, 2.0));  // 2 m of trajectory
  const ModelId m3 = memory.AddModel(Words({{20, 25}}, 1.0));
  const ModelId m5 = memory.AddModel(Words({{40, 45}}, 4.0));  // 4 m
  memory.SetEdge(m1, m3, 0.5);  // a cluster of two, whatever its lengths
  memory.Recluster({m1, m2, m5});
  learner.ReduceSingletons();
  EXPECT_FALSE(memory.HasModel(m2));
  EXPECT_TRUE(memory.HasModel(m5));
  EXPECT_TRUE(memory.HasModel(m1));
  EXPECT_TRUE(memory.HasModel(m3));
}

TEST(GraphClusterer, AModelWhollyIncludedInAnotherIsDiscardedAndItsLinksPassOn) {
  GraphClusterer learner(GraphClusterer::Options{});
  ClusterMemory& memory = learner.mutable_memory();
  const ModelId big = memory.AddModel(Words({{0, 40}}));
  const ModelId other = memory.AddModel(Words({{30, 60}}));
  const ModelId small = memory.AddModel(Words({{0, 10}}));
  std::set<ModelId> touched;
  EXPECT_FALSE(learner.UpdateSimilarityGraph(small, {big, other}, touched));
  EXPECT_FALSE(memory.HasModel(small));
  // ...and the reverse: a model in memory wholly included in the candidate goes.
  const ModelId bigger = memory.AddModel(Words({{0, 45}}));
  EXPECT_TRUE(learner.UpdateSimilarityGraph(bigger, {big, other}, touched));
  EXPECT_FALSE(memory.HasModel(big));
  EXPECT_TRUE(memory.Edges(bigger).contains(other));
}

TEST(GraphClusterer, LearnsNewObjectsAsSingletonsAndGroupsOverlappingObservations) {
  GraphClusterer learner(GraphClusterer::Options{});
  const LearnResult first = learner.Learn(Words({{0, 20}}));
  EXPECT_TRUE(first.is_new);
  EXPECT_EQ(first.recognised, 0u);
  const LearnResult unrelated = learner.Learn(Words({{100, 120}}));
  EXPECT_TRUE(unrelated.is_new);
  EXPECT_NE(unrelated.cluster, first.cluster);
  EXPECT_DOUBLE_EQ(unrelated.score, 0.0);
  // Another side of the first object: half known, half new.
  const LearnResult second = learner.Learn(Words({{10, 30}}));
  EXPECT_EQ(second.recognised, first.cluster);
  EXPECT_DOUBLE_EQ(second.score, 0.5);
  EXPECT_FALSE(second.is_new);
  EXPECT_EQ(second.cluster, first.cluster);
  EXPECT_EQ(learner.memory().clusters().size(), 2u);
}

// Thesis 6.5's semi-supervision, transitively: an unnamed model linked to two named ones
// must not keep the two names in one cluster. It stays with the name it is more like.
TEST(GraphClusterer, NamesAreSeparatedThroughAnUnnamedModelLinkedToBoth) {
  GraphClusterer learner(GraphClusterer::Options{});
  std::map<ModelId, std::string> names;
  learner.SetModelClasses([&names](ModelId m) { return names.contains(m) ? names.at(m) : std::string(); });
  const ModelId chair = learner.Learn(Words({{0, 20}})).kept_as;
  const ModelId table = learner.Learn(Words({{100, 120}})).kept_as;
  const ModelId between = learner.Learn(Words({{0, 10}, {100, 104}})).kept_as;
  ASSERT_EQ(learner.memory().clusters().size(), 1u) << "the unnamed model links the two";
  names = {{chair, "chair"}, {table, "table"}};
  const LearnResult separated = learner.SeparateClasses();
  EXPECT_FALSE(separated.changes.clusters.empty());
  EXPECT_EQ(Partition(learner.memory()), (std::set<std::set<ModelId>>{{chair, between}, {table}}));
  EXPECT_TRUE(learner.SeparateClasses().changes.clusters.empty()) << "nothing is left to separate";
}

TEST(SequentialClusterer, JoinsTheBestClusterAboveTheThresholdElseStartsOne) {
  SequentialClusterer learner(SequentialClusterer::Options{0.5});
  const LearnResult a = learner.Learn(Words({{0, 20}}));
  EXPECT_TRUE(a.is_new);
  const LearnResult b = learner.Learn(Words({{5, 20}, {50, 55}}));  // 15 of 20 known: 0.75
  EXPECT_EQ(b.cluster, a.cluster);
  EXPECT_DOUBLE_EQ(b.score, 0.75);
  const LearnResult c = learner.Learn(Words({{15, 25}}));  // 5 of 10 in the merged model: not above 0.5
  EXPECT_TRUE(c.is_new);
  EXPECT_EQ(learner.memory().clusters().size(), 2u);
  EXPECT_EQ(learner.memory().clusters().at(a.cluster).members.size(), 2u);
}

}  // namespace
}  // namespace semap

namespace semap {
namespace {

// Checks the memory's invariants; returns the first broken one, or "".
std::string BrokenInvariant(const ClusterMemory& memory, const GraphClusterer::Options& options) {
  std::size_t singletons = 0;
  for (const auto& [id, cluster] : memory.clusters()) {
    if (cluster.members.size() > options.max_models_per_cluster) return "cluster " + std::to_string(id) + " too big";
    singletons += cluster.members.size() == 1;
    MergedModel expected;
    for (ModelId m : cluster.members) expected.Add(memory.model(m).graph);
    if (!(expected == cluster.merged)) return "cluster " + std::to_string(id) + "'s merged model is not its union";
    // A cluster is a connected component: its members reach each other and nothing else.
    const std::vector<std::set<ModelId>> components = memory.Components({*cluster.members.begin()});
    if (components.size() != 1 || components[0] != cluster.members) return "cluster " + std::to_string(id) + " is no component";
  }
  if (singletons > options.max_singletons) return "too many singletons";
  std::size_t clustered = 0;
  for (const auto& [id, model] : memory.models()) {
    if (memory.Edges(id).size() > options.max_edges_per_model) return "model " + std::to_string(id) + " has too many edges";
    for (const auto& [n, w] : memory.Edges(id)) {
      if (!memory.HasModel(n) || memory.Edges(n).at(id) != w) return "edge " + std::to_string(id) + " is not symmetric";
    }
    clustered += memory.ClusterOf(id) != 0;
    // Unions keep their parts: what a model holds is what they hold together.
    GraphOfViews of_parts;
    for (const Observation& part : PartsOf(model)) {
      if (!part.parts.empty()) return "model " + std::to_string(id) + " has a part with parts";
      of_parts = Union(of_parts, part.graph);
    }
    if (!(of_parts == model.graph)) return "model " + std::to_string(id) + " is not the union of its parts";
  }
  if (clustered != memory.models().size()) return "a model is in no cluster";
  return "";
}

class LongRandomRun : public ::testing::TestWithParam<bool> {};

TEST_P(LongRandomRun, KeepsEveryInvariantAfterEveryStepAndRepeatsExactly) {
  eval::ClusteringSimulationOptions simulation;
  simulation.objects = 12;
  simulation.models = 600;
  simulation.seed = 5;
  const std::vector<eval::SimulatedModel> models = eval::SimulateModels(simulation);
  GraphClusterer::Options options = GetParam() ? GraphClusterer::Options::Consolidating() : GraphClusterer::Options{};
  options.max_singletons = 10;  // reached early, so that singleton reduction runs
  GraphClusterer learner(options), again(options);
  for (std::size_t i = 0; i < models.size(); ++i) {
    learner.Learn(models[i].observation);
    const std::string broken = BrokenInvariant(learner.memory(), options);
    ASSERT_EQ(broken, "") << "after step " << i + 1;
    // Classification through the word index agrees with comparing every merged model.
    const GraphOfViews& next = models[(i + 1) % models.size()].observation.graph;
    for (const ClusterScore& s : Classify(next, learner.memory())) {
      ASSERT_DOUBLE_EQ(s.inclusion, learner.memory().clusters().at(s.cluster).merged.Inclusion(next)) << "step " << i + 1;
    }
  }
  for (const eval::SimulatedModel& m : models) again.Learn(m.observation);
  EXPECT_TRUE(learner.memory() == again.memory()) << "the same models in the same order gave another memory";
  EXPECT_GT(learner.memory().clusters().size(), 1u);
}

// Refining with hindsight takes a union apart again: each group of its parts becomes a
// model of its own in its cluster, and the memory keeps every invariant.
TEST(GraphClusterer, AUnionIsTakenApartIntoModelsOfItsPartsAndTheMemoryStaysWhole) {
  eval::ClusteringSimulationOptions simulation;
  simulation.objects = 6;
  simulation.models = 200;
  simulation.seed = 2;
  GraphClusterer::Options options = GraphClusterer::Options::Consolidating();
  GraphClusterer learner(options);
  for (const eval::SimulatedModel& m : eval::SimulateModels(simulation)) learner.Learn(m.observation);
  ModelId united = 0;
  for (const auto& [id, model] : learner.memory().models()) {
    if (model.parts.size() >= 3) united = id;
  }
  ASSERT_NE(united, 0u) << "the consolidating learner made a union of three parts or more";
  const std::vector<Observation> parts = PartsOf(learner.memory().model(united));
  EXPECT_FALSE(learner.SplitModel(united, {{0}}).ok()) << "the groups must hold every part";
  EXPECT_FALSE(learner.SplitModel(united, {{0, 0}, {1}}).ok()) << "each part once";
  EXPECT_FALSE(learner.SplitModel(999999, {{0}}).ok()) << "an unknown model";
  std::vector<std::size_t> rest;
  for (std::size_t i = 1; i < parts.size(); ++i) rest.push_back(i);
  absl::StatusOr<std::vector<ModelId>> made = learner.SplitModel(united, {{0}, rest});
  ASSERT_TRUE(made.ok()) << made.status();
  ASSERT_EQ(made->size(), 2u);
  EXPECT_FALSE(learner.memory().HasModel(united));
  EXPECT_TRUE(learner.memory().model((*made)[0]).graph == parts[0].graph) << "one part: the observation as learned";
  EXPECT_EQ(learner.memory().model((*made)[1]).parts.size(), rest.size());
  EXPECT_EQ(BrokenInvariant(learner.memory(), options), "");
}

// Thesis 6.4.2: "the system perfectly learns the ten objects by producing ten
// non-corrupted clusters". Graph clustering as written does not (it keeps a cluster per
// stretch of an object it saw); the consolidating variant does, in this world.
TEST(GraphClusterer, ConsolidatingLearnsTheTenSimulatedObjectsInTenCleanClustersWhereTheLiteralOneDuplicates) {
  const eval::ClusteringSimulationOptions simulation;  // the thesis's: 10 objects, 2000 models, 30 %, 5 %
  ASSERT_EQ(simulation.seed, 1u);
  const std::vector<eval::SimulatedModel> models = eval::SimulateModels(simulation);
  GraphClusterer literal(GraphClusterer::Options{}), consolidating(GraphClusterer::Options::Consolidating());
  eval::ModelObjects literal_objects, consolidating_objects;
  for (const eval::SimulatedModel& m : models) {
    eval::TrackProvenance(literal.Learn(m.observation), m.object, literal_objects);
    eval::TrackProvenance(consolidating.Learn(m.observation), m.object, consolidating_objects);
  }
  const eval::ClusteringCounts ours = eval::CountClusters(consolidating.memory(), consolidating_objects);
  EXPECT_EQ(ours.learned, 10);
  EXPECT_EQ(ours.corrupted, 0);
  EXPECT_EQ(ours.clusters, 10);
  EXPECT_LT(ours.models, 60u) << "memory should have converged to a few united models per object";
  const eval::ClusteringCounts thesis_literal = eval::CountClusters(literal.memory(), literal_objects);
  EXPECT_EQ(thesis_literal.learned, 10);
  EXPECT_GT(thesis_literal.duplicates, 100);
}

INSTANTIATE_TEST_SUITE_P(LiteralAndConsolidating, LongRandomRun, ::testing::Bool(),
                         [](const auto& param_info) { return param_info.param ? "Consolidating" : "Literal"; });

}  // namespace
}  // namespace semap
