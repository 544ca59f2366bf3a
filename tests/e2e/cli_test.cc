// The `semap` CLI against a real server.

#include <cstdlib>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"
#include "tests/e2e/e2e_support.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto started = ServerProcess::Start(dir_.File("data"));
    ASSERT_TRUE(started.ok()) << started.status();
    server_ = std::move(*started);
  }
  std::pair<int, std::string> Semap(std::vector<std::string> args) {
    args.insert(args.begin(), {"--server", server_->address()});
    return RunProgram(SEMAP_CLI_BINARY, args);
  }
  TempDir dir_;
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(CliTest, CreatesListsShowsExportsAndDeletesMaps) {
  EXPECT_THAT(Semap({"health"}).second, HasSubstr("SERVING"));
  auto [created, created_out] = Semap({"map", "create", "room", "--name", "Room"});
  EXPECT_EQ(created, 0) << created_out;
  client::SemapClient client(server_->address());
  ASSERT_EQ(StreamAll(client, RoomWireFrames(6, "room")).summary.frames_accepted, 6u);

  auto [listed, list_out] = Semap({"maps"});
  EXPECT_EQ(listed, 0);
  EXPECT_THAT(list_out, HasSubstr("room \"Room\": 0.05 m cells"));
  auto [json_code, json] = Semap({"--json", "map", "show", "room"});
  EXPECT_EQ(json_code, 0);
  EXPECT_THAT(json, HasSubstr("\"site_id\": \"room\""));
  EXPECT_THAT(json, HasSubstr("\"frames_accepted\": \"6\""));

  const std::string pgm = dir_.File("room.pgm"), png = dir_.File("room.png");
  auto [exported, export_out] = Semap({"map", "export", "room", pgm});
  EXPECT_EQ(exported, 0) << export_out;
  EXPECT_THAT(ReadFileBytes(dir_.File("room.yaml")), HasSubstr("image: room.pgm\n"));
  EXPECT_EQ(Semap({"map", "export", "room", png}).first, 0);
  const cv::Mat from_pgm = cv::imread(pgm, cv::IMREAD_UNCHANGED), from_png = cv::imread(png, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(from_pgm.empty());
  EXPECT_NEAR(from_pgm.cols * 0.05, 6.0, 0.16);
  EXPECT_EQ(cv::norm(from_pgm, from_png, cv::NORM_INF), 0.0);

  EXPECT_EQ(Semap({"map", "delete", "room"}).first, 0);
  auto [missing, missing_out] = Semap({"map", "show", "room"});
  EXPECT_EQ(missing, 1);
  EXPECT_THAT(missing_out, HasSubstr("NOT_FOUND: site 'room' does not exist"));
}

TEST_F(CliTest, ReadsTheServerFromTheEnvironmentAndReportsBadUsage) {
  setenv("SEMAP_SERVER", server_->address().c_str(), 1);
  auto [code, out] = RunProgram(SEMAP_CLI_BINARY, {"health"});
  unsetenv("SEMAP_SERVER");
  EXPECT_EQ(code, 0);
  EXPECT_THAT(out, HasSubstr(server_->address() + ": SERVING"));
  EXPECT_EQ(Semap({"map", "export", "room", dir_.File("x.jpg")}).first, 2);
  EXPECT_EQ(Semap({"frobnicate"}).first, 2);
  auto [unreachable, why] = RunProgram(SEMAP_CLI_BINARY, {"--server", "127.0.0.1:1", "maps"});
  EXPECT_EQ(unreachable, 1);
  EXPECT_THAT(why, HasSubstr("127.0.0.1:1"));
}

TEST_F(CliTest, ObjectCommandsListNameFindAndDrawTheLearnedObjects) {
  ASSERT_EQ(Semap({"map", "create", "house"}).first, 0);
  sim::ScenarioOptions options = sim::HouseDays(3, 1);
  options.site_id = "house";
  auto runner = *sim::ScenarioRunner::Create(options);
  std::vector<v1::SensorFrame> day;
  while (std::optional<sim::SimFrame> f = runner->Next()) day.push_back(agent::ToProto(f->frame));
  client::SemapClient client(server_->address());
  ASSERT_EQ(StreamAll(client, day).summary.frames_accepted, day.size());

  // The day that makes the map learns nothing new but the walking person: --moving lists
  // what moves on its own too.
  auto [listed, table] = Semap({"objects", "house", "--moving"});
  ASSERT_EQ(listed, 0) << table;
  EXPECT_THAT(table, HasSubstr("LAST SEEN AT (m)"));
  EXPECT_THAT(table, HasSubstr("moves on its own"));
  EXPECT_THAT(Semap({"objects", "house"}).second, Not(HasSubstr("moves on its own")));
  auto [json_code, json] = Semap({"--json", "objects", "house", "--moving"});
  ASSERT_EQ(json_code, 0);
  const std::size_t at = json.find("\"object_id\": \"");
  ASSERT_NE(at, std::string::npos) << json;
  const std::string id = json.substr(at + 14, json.find('"', at + 14) - at - 14);
  auto [labelled, said] = Semap({"label", "house", id, "red armchair"});
  EXPECT_EQ(labelled, 0) << said;
  EXPECT_THAT(said, HasSubstr("is now \"red armchair\""));
  auto [found, where] = Semap({"where-is", "house", "red armchair"});
  EXPECT_EQ(found, 0) << where;
  EXPECT_THAT(where, HasSubstr("last seen ("));
  auto [shown, detail] = Semap({"object", "house", id});
  EXPECT_EQ(shown, 0) << detail;
  EXPECT_THAT(detail, HasSubstr("newest sightings:"));
  EXPECT_THAT(Semap({"objects", "house", "--labelled", "--moving"}).second, HasSubstr("red armchair"));
  EXPECT_EQ(Semap({"objects", "house", "--near", "0", "0", "0"}).first, 2) << "radius must be over 0";
  EXPECT_EQ(Semap({"where-is", "house", "nothing by this name"}).first, 1);
  EXPECT_EQ(Semap({"label", "house", id}).first, 2) << "neither a name nor --remove";
  ASSERT_EQ(Semap({"label", "house", id, "--remove"}).first, 0);
  EXPECT_EQ(Semap({"where-is", "house", "red armchair"}).first, 1);
  // At most three looks, each with the way there and round the thing.
  auto [looked, looks] = Semap({"looks", "house", "--from", "0", "0", "--max", "3"});
  EXPECT_EQ(looked, 0) << looks;
  std::size_t routes = 0;
  for (std::size_t p = looks.find("then round it"); p != std::string::npos; p = looks.find("then round it", p + 1)) {
    ++routes;
  }
  EXPECT_LE(routes, 3u) << looks;
  EXPECT_TRUE(routes > 0 || looks.find("nothing to look at again") != std::string::npos) << looks;
  EXPECT_EQ(Semap({"looks", "house", "--max", "0"}).first, 2) << "at least 1";
  EXPECT_EQ(Semap({"looks", "house", "--max", "21"}).first, 1) << "the server takes at most 20";
  EXPECT_EQ(Semap({"looks", "nowhere"}).first, 1);
  // Refining now, as the server does once the site is idle.
  auto [refined, report] = Semap({"refine", "house"});
  EXPECT_EQ(refined, 0) << report;
  EXPECT_THAT(report, HasSubstr("refined house over"));
  EXPECT_EQ(Semap({"refine", "nowhere"}).first, 1);
  EXPECT_EQ(Semap({"refine"}).first, 2) << "a site is needed";
  // Asking: the questions print with how to answer them, and pictures are written.
  const std::string pictures = dir_.File("");
  auto [asked, questions] = Semap({"questions", "house", "--max", "20", "--pictures", pictures});
  EXPECT_EQ(asked, 0) << questions;
  EXPECT_TRUE(questions.find("semap answer house") != std::string::npos ||
              questions.find("no questions") != std::string::npos) << questions;
  auto [answered, told] = Semap({"answer", "house", "name:" + id, "bin"});
  EXPECT_EQ(answered, 0) << told;
  EXPECT_THAT(told, HasSubstr("LABELLED"));
  EXPECT_EQ(Semap({"answer", "house", "name:1"}).first, 2) << "an answer is needed";
  EXPECT_EQ(Semap({"answer", "house", "bogus", "same"}).first, 1);
  // People are counted per square and hour.
  auto [counted, people] = Semap({"people", "house"});
  EXPECT_EQ(counted, 0) << people;
  EXPECT_THAT(people, HasSubstr("sighting(s) of people"));
  EXPECT_THAT(people, HasSubstr(" UTC  x "));
  EXPECT_EQ(Semap({"people", "nowhere"}).first, 1);
  const std::string png = dir_.File("objects.png");
  ASSERT_EQ(Semap({"map", "export", "house", png, "--objects"}).first, 0);
  const cv::Mat image = cv::imread(png, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.channels(), 3) << "the objects are drawn in colour";
}

}  // namespace
}  // namespace semap::testing
