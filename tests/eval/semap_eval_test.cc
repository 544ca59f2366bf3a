// semap-eval as a user runs it: a small recognition suite writes its tables and figures
// and ends with one JSON line of rates; bad usage is refused with a reason.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

std::string LastLine(const std::string& output) {
  std::string line, last;
  std::istringstream in(output);
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

// The number after "key": in a flat JSON object, or -1.
double JsonNumber(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return -1.0;
  return std::stod(json.substr(at + key.size() + 3));
}

TEST(SemapEval, ASmallRecognitionRunWritesTablesFiguresAndAJsonLine) {
  TempDir dir;
  const std::string out = dir.File("eval");
  const auto [code, output] = RunProgram(SEMAP_EVAL_BINARY, {"recognition", "--out", out, "--trials", "2",
                                                             "--objects", "box_small,bin_round,armchair_red,luggage",
                                                             "--approach-runs", "3", "--laser-rate", "5",
                                                             "--experiments", "cde"});
  ASSERT_EQ(code, 0) << output;
  for (const char* file : {"c_bag_against_graph.csv", "c_bag_against_graph_1.png", "c_bag_against_graph_2.png",
                           "d_similarities.csv", "e_merging.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  std::ifstream similarities(out + "/d_similarities.csv");
  std::string header;
  std::getline(similarities, header);
  EXPECT_EQ(header, "similarity,recognition_rate,thesis_rate,tests");
  int rows = 0;
  for (std::string line; std::getline(similarities, line);) rows += !line.empty();
  EXPECT_EQ(rows, 13);  // the thesis's ten, nodes only, edges only and the overlap coefficient

  const std::string json = LastLine(output);
  ASSERT_EQ(json.front(), '{') << json;
  ASSERT_EQ(json.back(), '}') << json;
  // Four objects of clearly different shapes and sizes: graph-of-views with TLD and size
  // words tells them apart far better than chance (25 %).
  const double graph = JsonNumber(json, "precise_graph_of_views");
  EXPECT_GE(graph, 0.75) << json;
  EXPECT_LE(graph, 1.0);
  EXPECT_GE(JsonNumber(json, "similarity_normalized_jmi"), 0.75) << json;
  EXPECT_GT(JsonNumber(json, "approach_views"), 100) << json;
}

// Table 5.5 with the camera: the approach runs' camera views are recorded and described,
// and every rule is scored. Four objects, two of one shape: the camera's shape and
// contrast words alone recognise them better than chance (25 %).
TEST(SemapEval, ModalitiesAllScoresEachDescriptorTypeWithTheCamera) {
  TempDir dir;
  const std::string out = dir.File("eval");
  const auto [code, output] =
      RunProgram(SEMAP_EVAL_BINARY, {"recognition", "--out", out, "--trials", "2", "--objects",
                                     "box_small,bin_round,armchair_red,armchair_black", "--approach-runs", "3",
                                     "--laser-rate", "5", "--experiments", "f"});
  ASSERT_EQ(code, 0) << output;
  std::ifstream table(out + "/f_modalities.csv");
  std::string header;
  std::getline(table, header);
  EXPECT_EQ(header, "rule,real_precision,apparent_precision,armchair_pair_precision,tests");
  std::map<std::string, double> real;
  for (std::string line; std::getline(table, line);) {
    if (line.empty()) continue;
    const std::size_t comma = line.find(',');
    real[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
  }
  EXPECT_EQ(real.size(), 12u);  // all five, each alone, all but each, the laser's two
  EXPECT_GT(real["only surflet"], 40.0);  // measured 68.8
  EXPECT_GT(real["only tbgr"], 40.0);     // 87.5
  EXPECT_GE(real["complete graph-of-views"], 75.0);
  const std::string json = LastLine(output);
  EXPECT_GT(JsonNumber(json, "approach_camera_views"), 50) << json;  // 198
}

TEST(SemapEval, ClusteringSimWritesTheEvolutionOfBothLearnersAndLearnsTheObjects) {
  TempDir dir;
  const std::string out = dir.File("eval");
  const auto [code, output] = RunProgram(SEMAP_EVAL_BINARY, {"clustering-sim", "--out", out, "--models", "400",
                                                             "--sweep-objects", "none", "--worlds", "2"});
  ASSERT_EQ(code, 0) << output;
  for (const char* file : {"clustering_sim_evolution.csv", "clustering_sim_evolution_1.png",
                           "clustering_sim_evolution_2.png", "clustering_sim_evolution_3.png",
                           "clustering_sim_worlds.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  const std::string json = LastLine(output);
  // Graph clustering as written never corrupts this simulation and learns all 10 objects
  // (it keeps duplicates: docs/results.md).
  EXPECT_EQ(JsonNumber(json, "graph_learned"), 10) << json;
  EXPECT_EQ(JsonNumber(json, "graph_corrupted"), 0) << json;
  EXPECT_LE(JsonNumber(json, "graph_models_kept"), 400) << json;
  EXPECT_EQ(JsonNumber(json, "sequential_models_kept"), 400) << json;  // it never forgets
  // Two worlds, each learned by all three learners and by the server's learner with its
  // object memory over it.
  EXPECT_EQ(JsonNumber(json, "worlds"), 2) << json;
  EXPECT_EQ(JsonNumber(json, "graph_worlds_learned"), 20) << json;
  EXPECT_GE(JsonNumber(json, "graph_objects_worlds_clusters"), 2) << json;
  std::ifstream worlds(out + "/clustering_sim_worlds.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(worlds, line)) ++rows;
  EXPECT_EQ(rows, 8);
}

TEST(SemapEval, ClusteringComparesTheLearnersOnApproachRunsWithLabelByClusterMatrices) {
  TempDir dir;
  const std::string out = dir.File("eval");
  const auto [code, output] =
      RunProgram(SEMAP_EVAL_BINARY, {"clustering", "--out", out, "--objects", "box_small,bin_round,armchair_red,luggage",
                                     "--approach-runs", "4", "--laser-rate", "5"});
  ASSERT_EQ(code, 0) << output;
  for (const char* file : {"clustering_approach.csv", "clustering_approach_1.png", "clustering_approach_2.png",
                           "clustering_approach_3.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  const std::string json = LastLine(output);
  EXPECT_EQ(JsonNumber(json, "approach_objects"), 4) << json;
  EXPECT_EQ(JsonNumber(json, "approach_models"), 16) << json;
  // Four clearly different objects: graph clustering learns at least three of them.
  EXPECT_GE(JsonNumber(json, "approach_graph_learned"), 3) << json;
}

TEST(SemapEval, LiveStreamsDaysThroughAServerItStartsAndScoresTheObjectMemory) {
  TempDir dir;
  const std::string out = dir.File("eval");
  const auto [code, output] = RunProgram(SEMAP_EVAL_BINARY, {"live", "--out", out, "--seeds", "1", "--runs", "2",
                                                             "--laser-rate", "4", "--look-again", "0.3",
                                                             "--server-binary", SEMAP_SERVER_BINARY_PATH});
  ASSERT_EQ(code, 0) << output;
  for (const char* file : {"live.csv", "live_1.png", "live_observations.csv", "live_where_is.csv", "live_rules.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  const std::string json = LastLine(output);
  EXPECT_EQ(JsonNumber(json, "live_seeds"), 1.0) << json;
  // Two days of the house: objects were learned, and each is of at least one real thing.
  EXPECT_GT(JsonNumber(json, "live_learned_per_distinct_mean"), 0.0) << json;
  EXPECT_GE(JsonNumber(json, "live_join_rate_mean"), 0.0) << json;
  std::ifstream observations(out + "/live_observations.csv");
  std::string header, first;
  std::getline(observations, header);
  EXPECT_EQ(header,
            "seed,session,track,day,views,truth,object,object_now,is_new,score,recognised,rule,x,y,candidates,looking");
  EXPECT_TRUE(static_cast<bool>(std::getline(observations, first))) << "observations were learned";
  // Every learned observation names the rule that chose its object; the first is new.
  EXPECT_NE(first.find(",new,"), std::string::npos) << first;
  EXPECT_TRUE(first.ends_with(",,0")) << "the first was like nothing known (no candidates), learned on a tour";
  // Later ones list what they looked like: "id:likeness:here:colour"; the second day's
  // looks (--look-again) made some.
  int with_candidates = 0, while_looking = 0;
  for (std::string row; std::getline(observations, row);) {
    const std::string candidates = row.substr(0, row.rfind(','));
    const std::string last = candidates.substr(candidates.rfind(',') + 1);
    if (std::count(last.begin(), last.end(), ':') >= 3) ++with_candidates;
    while_looking += row.ends_with(",1");
  }
  EXPECT_GT(with_candidates, 0);
  EXPECT_GT(while_looking, 0) << "the second day looked again";
  EXPECT_GT(JsonNumber(json, "live_look_metres_per_day_mean"), 0.0) << json;
  std::ifstream rules(out + "/live_rules.csv");
  std::string rules_header, rule_row;
  std::getline(rules, rules_header);
  EXPECT_EQ(rules_header, "seed,rule,decisions,right,wrong,unknown");
  int rows = 0;
  while (std::getline(rules, rule_row)) ++rows;
  EXPECT_GE(rows, 2) << "new, and at least one rule that joined";
}

// The localisation suite on a slice of its matrix (the whole, and where it falls short
// of issue 12's bar, is in docs/results.md): a second session in the hall, symmetric
// but for one pillar, with the SICK laser and 3 % odometry scale error; the empty hall;
// the sparse fhw log split in two. Seed 1 measured 1.0 of frames within 10 cm and 2
// degrees in the hall and 1.0 of fhw's placed (0.94 and 0.99 before the Cauchy-weighted,
// thinned matching and the lead evidence); the thresholds stay where other seeds reach.
TEST(SemapEval, LocalisationPlacesASecondSessionAndTracksNothingWhereNothingMoves) {
  TempDir dir;
  const std::string out = dir.File("eval");
  const auto [code, output] = RunProgram(SEMAP_EVAL_BINARY, {"localisation", "--out", out, "--seeds", "1",
                                                             "--loc-worlds", "hall", "--lasers", "sick",
                                                             "--odometry", "scale3", "--logs", "none",
                                                             "--sparse-logs", "fhw-corrected.log.gz",
                                                             "--laser-rate", "8", "--frames", "on"});
  ASSERT_EQ(code, 0) << output;
  for (const char* file : {"localisation.csv", "localisation_1.png", "localisation_summary.csv", "localisation_empty.csv",
                           "localisation_frames.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  // Every second-session frame of every case, the empty hall's too, with its truth.
  std::ifstream frames(out + "/localisation_frames.csv");
  std::string line;
  ASSERT_TRUE(static_cast<bool>(std::getline(frames, line)));
  EXPECT_EQ(line, "kind,place,laser,odometry,seed,frame,localised,score,truth_x,truth_y,truth_theta,placed_x,placed_y,"
                  "placed_theta,error_m,error_rad");
  std::map<std::string, int> rows_by_kind;
  while (std::getline(frames, line)) ++rows_by_kind[line.substr(0, line.find(','))];
  EXPECT_GT(rows_by_kind["world"], 1000);
  EXPECT_EQ(rows_by_kind["world"], rows_by_kind["empty-world"]) << "the same tour, with and without objects";
  EXPECT_EQ(rows_by_kind["sparse-log"], 244);
  const std::string json = LastLine(output);
  ASSERT_EQ(json.front(), '{') << json;
  EXPECT_EQ(JsonNumber(json, "cases"), 3) << json;
  EXPECT_GE(JsonNumber(json, "worlds_within_min"), 0.8) << json;
  EXPECT_EQ(JsonNumber(json, "worlds_wrong_frames"), 0) << json;
  EXPECT_GE(JsonNumber(json, "sparse_logs_placed_min"), 0.85) << json;
  EXPECT_LE(JsonNumber(json, "logs_wrong_frames"), 5) << json;  // of 244, a frame every 1.6 m
  EXPECT_EQ(JsonNumber(json, "empty_long_tracks_per_1000_max"), 0) << json;
}

TEST(SemapEval, RefusesBadUsageNamingTheProblem) {
  auto [code, output] = RunProgram(SEMAP_EVAL_BINARY, {"recognition", "--trials", "0"});
  EXPECT_EQ(code, 2);
  EXPECT_NE(output.find("--trials"), std::string::npos) << output;
  std::tie(code, output) = RunProgram(SEMAP_EVAL_BINARY, {"astrology"});
  EXPECT_EQ(code, 2);
  EXPECT_NE(output.find("clustering-sim"), std::string::npos) << output;  // names the suites
  std::tie(code, output) = RunProgram(SEMAP_EVAL_BINARY, {"recognition", "--objects", "unicorn", "--experiments", "c"});
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("unicorn"), std::string::npos) << output;
  std::tie(code, output) = RunProgram(SEMAP_EVAL_BINARY, {"localisation", "--frames", "maybe"});
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("--frames"), std::string::npos) << output;
  std::tie(code, output) = RunProgram(SEMAP_EVAL_BINARY, {"--help"});
  EXPECT_EQ(code, 0);
  EXPECT_NE(output.find("usage: semap-eval recognition"), std::string::npos);
}

}  // namespace
}  // namespace semap::testing
