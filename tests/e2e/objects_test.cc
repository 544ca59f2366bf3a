// The Objects service of a real server: objects learned from simulated days are listed,
// found, named and followed; names survive a restart; watchers get events; bad queries
// get clear statuses; tracks still open when a stream ends are learned.

#include <atomic>
#include <iostream>
#include <set>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/objects_client.h"
#include "robot-agent/look_again.h"
#include "robot-agent/sim/scenario.h"
#include "robot-agent/sim/truth_mapping.h"
#include "tests/e2e/e2e_support.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

using ::testing::HasSubstr;

// The house's days at 8 scans a second, each day's frames on the wire.
std::vector<std::vector<v1::SensorFrame>> Days(uint64_t seed, int days) {
  sim::ScenarioOptions options = sim::HouseDays(seed, days);
  options.site_id = "house";
  auto runner = *sim::ScenarioRunner::Create(options);
  std::vector<std::vector<v1::SensorFrame>> out(days);
  while (std::optional<sim::SimFrame> f = runner->Next()) out[f->truth.run].push_back(agent::ToProto(f->frame));
  return out;
}

// Every live object. On the day that makes the map nothing is new but the walking person,
// whose objects ListObjects leaves out unless asked (`include_moving`): the tests of the
// object machinery take whatever was learned.
std::vector<v1::ObjectSummary> All(client::ObjectsClient& objects, const std::string& site, bool include_moving = true) {
  v1::ListObjectsRequest request;
  request.set_site_id(site);
  request.set_include_moving(include_moving);
  request.set_page_size(3);  // several pages
  absl::StatusOr<std::vector<v1::ObjectSummary>> listed = objects.ListObjects(request);
  EXPECT_TRUE(listed.ok()) << listed.status();
  return listed.ok() ? *listed : std::vector<v1::ObjectSummary>{};
}

class ObjectsService : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::move(*ServerProcess::Start(dir_.File("data")));
    client_ = std::make_unique<client::SemapClient>(server_->address());
    objects_ = std::make_unique<client::ObjectsClient>(client_->channel(), server_->address());
    ASSERT_TRUE(client_->CreateMap("house", "", 0.0).ok());
  }
  void Restart(const std::vector<std::string>& server_args = {}) {
    ASSERT_EQ(server_->Stop(SIGTERM), 0);
    server_ = std::move(*ServerProcess::Start(dir_.File("data"), server_args));
    client_ = std::make_unique<client::SemapClient>(server_->address());
    objects_ = std::make_unique<client::ObjectsClient>(client_->channel(), server_->address());
  }

  TempDir dir_;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<client::SemapClient> client_;
  std::unique_ptr<client::ObjectsClient> objects_;
};

TEST_F(ObjectsService, LearnedObjectsAreListedFoundNamedAndKeepTheirNameAcrossARestart) {
  const auto days = Days(3, 2);
  ASSERT_EQ(StreamAll(*client_, days[0]).summary.frames_accepted, days[0].size());
  const std::vector<v1::ObjectSummary> listed = All(*objects_, "house");
  ASSERT_GE(listed.size(), 3u);
  std::set<uint64_t> ids;
  uint64_t sightings = 0;
  for (const v1::ObjectSummary& o : listed) {
    EXPECT_TRUE(ids.insert(o.object_id()).second) << "pages must not repeat objects";
    EXPECT_TRUE(o.has_position()) << "a split part starts where its object was";
    EXPECT_GT(o.model_count(), 0u);
    sightings += o.sighting_count();
  }
  EXPECT_GT(sightings, listed.size()) << "objects are seen more than once";
  // The most seen object, named as a user would name it.
  const v1::ObjectSummary most = *std::max_element(listed.begin(), listed.end(), [](const auto& a, const auto& b) {
    return a.sighting_count() < b.sighting_count();
  });
  absl::StatusOr<v1::ObjectDetail> detail = objects_->GetObject("house", most.object_id(), 5);
  ASSERT_TRUE(detail.ok()) << detail.status();
  ASSERT_GT(detail->sightings_size(), 0);
  EXPECT_LE(detail->sightings_size(), 5);
  for (int k = 1; k < detail->sightings_size(); ++k) {
    EXPECT_GE(detail->sightings(k - 1).seen_at(), detail->sightings(k).seen_at()) << "newest first";
  }
  EXPECT_GT(detail->view_count(), 0u);
  EXPECT_GT(detail->model_size(), 0u);
  ASSERT_TRUE(objects_->LabelObject("house", most.object_id(), "  storage box ").ok());

  Restart();
  v1::WhereIsRequest where;
  where.set_site_id("house");
  where.set_label("storage box");
  absl::StatusOr<v1::WhereIsResponse> found = objects_->WhereIs(where);
  ASSERT_TRUE(found.ok()) << found.status();
  EXPECT_EQ(found->object().object_id(), most.object_id());
  ASSERT_GT(found->places_size(), 0);
  EXPECT_TRUE(found->places(0).last_place());
  EXPECT_NEAR(found->places(0).position().x(), most.last_position().x(), 1e-9);
  EXPECT_GT(found->places(0).confidence(), 0.9) << "seen seconds ago";

  // A second day learns on from what was stored, and the name is still there.
  ASSERT_EQ(StreamAll(*client_, days[1]).summary.frames_accepted, days[1].size());
  absl::StatusOr<v1::WhereIsResponse> again = objects_->WhereIs(where);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->object().label(), "storage box");
  v1::ListObjectsRequest labelled;
  labelled.set_site_id("house");
  labelled.set_label_filter(v1::ListObjectsRequest::LABEL_FILTER_LABELLED);
  labelled.set_include_moving(true);  // what the first day learned is the walker's
  EXPECT_EQ(objects_->ListObjects(labelled)->size(), 1u);
}

TEST_F(ObjectsService, ThingsThatMoveOnTheirOwnAreListedOnlyWhenAskedFor) {
  ASSERT_EQ(StreamAll(*client_, Days(3, 1)[0]).summary.frames_accepted, Days(3, 1)[0].size());
  const std::vector<v1::ObjectSummary> every = All(*objects_, "house");
  const std::vector<v1::ObjectSummary> by_default = All(*objects_, "house", false);
  std::set<uint64_t> moving;
  for (const v1::ObjectSummary& o : every) {
    if (o.moves_on_its_own()) moving.insert(o.object_id());
  }
  ASSERT_FALSE(moving.empty()) << "the person walked through the house all day";
  EXPECT_EQ(by_default.size(), every.size() - moving.size());
  for (const v1::ObjectSummary& o : by_default) EXPECT_FALSE(moving.contains(o.object_id())) << o.object_id();
  v1::ObjectsNearRequest near;
  near.set_site_id("house");
  near.mutable_point()->set_x(0);
  near.mutable_point()->set_y(0);
  near.set_radius(1000);
  near.set_max_results(1000);
  absl::StatusOr<v1::ListObjectsResponse> around = objects_->ObjectsNear(near);
  ASSERT_TRUE(around.ok()) << around.status();
  EXPECT_EQ(static_cast<std::size_t>(around->objects_size()), by_default.size());
  near.set_include_moving(true);
  EXPECT_EQ(static_cast<std::size_t>(objects_->ObjectsNear(near)->objects_size()), every.size());

  // People are counted where and when they were seen instead: each moving object's last
  // place lies in a square counted within the last day.
  v1::PeopleSeenRequest people;
  people.set_site_id("house");
  absl::StatusOr<v1::PeopleSeenResponse> seen = objects_->PeopleSeen(people);
  ASSERT_TRUE(seen.ok()) << seen.status();
  ASSERT_GT(seen->counts_size(), 0);
  for (const v1::ObjectSummary& o : every) {
    if (!o.moves_on_its_own()) continue;
    bool counted = false;
    for (const v1::PeopleSeenCount& c : seen->counts()) {
      const double dx = o.last_position().x() - c.square_min().x(), dy = o.last_position().y() - c.square_min().y();
      counted = counted || (dx >= 0 && dx < c.square_m() && dy >= 0 && dy < c.square_m() && c.sightings() > 0);
    }
    EXPECT_TRUE(counted) << "object " << o.object_id() << " at " << o.last_position().ShortDebugString();
  }
  people.set_since(seen->counts(0).hour_start() + 7200);  // the future: nothing yet
  people.set_until(seen->counts(0).hour_start() + 3 * 7200);
  EXPECT_EQ(objects_->PeopleSeen(people)->counts_size(), 0);
  people.set_until(people.since() - 1);
  EXPECT_EQ(objects_->PeopleSeen(people).status().code(), absl::StatusCode::kInvalidArgument);
  people.clear_until();
  people.clear_since();
  people.set_max_results(2001);
  EXPECT_EQ(objects_->PeopleSeen(people).status().code(), absl::StatusCode::kInvalidArgument);
}

// Issue 27's searcher: an object seen gone from its place and not found again comes with
// the things that appeared since it was last seen there, most alike first; one not known
// to be gone comes with none.
TEST_F(ObjectsService, WhereIsOfAThingSeenGoneListsWhatAppearedSinceMostAlikeFirst) {
  for (const auto& day : Days(2, 3)) ASSERT_EQ(StreamAll(*client_, day).summary.frames_accepted, day.size());
  int gone = 0, with_candidates = 0;
  for (const v1::ObjectSummary& o : All(*objects_, "house")) {
    v1::WhereIsRequest where;
    where.set_site_id("house");
    where.set_object_id(o.object_id());
    where.set_max_results(3);
    absl::StatusOr<v1::WhereIsResponse> answer = objects_->WhereIs(where);
    ASSERT_TRUE(answer.ok()) << answer.status();
    const bool seen_gone = answer->places_size() > 0 && answer->places(0).seen_gone();
    gone += seen_gone;
    if (!seen_gone) {
      EXPECT_EQ(answer->candidates_size(), 0) << "object " << o.object_id() << " is not known to be gone";
      continue;
    }
    with_candidates += answer->candidates_size() > 0;
    EXPECT_LE(answer->candidates_size(), 3);
    for (int k = 0; k < answer->candidates_size(); ++k) {
      const v1::WhereIsCandidate& c = answer->candidates(k);
      EXPECT_NE(c.object().object_id(), o.object_id());
      EXPECT_GT(c.object().created_at(), answer->places(0).last_seen()) << "it appeared after the thing was last there";
      EXPECT_FALSE(c.object().moves_on_its_own());
      EXPECT_GT(c.likeness(), 0.0);
      EXPECT_FALSE(c.reason().empty());
      if (k > 0) {
        EXPECT_LE(c.likeness(), answer->candidates(k - 1).likeness()) << "most alike first";
      }
    }
  }
  std::cout << gone << " objects seen gone, " << with_candidates << " with candidates\n";
  EXPECT_GT(with_candidates, 0) << "three days of the house move things: some gone thing has candidates";
}

TEST_F(ObjectsService, LooksAgainAreRoutesThroughTheMapAndWhatTheyShowIsLearnedInTheSameSession) {
  sim::ScenarioOptions options = sim::HouseDays(2, 2);
  options.site_id = "house";
  auto runner = *sim::ScenarioRunner::Create(options);
  std::vector<std::vector<v1::SensorFrame>> days(2);
  while (std::optional<sim::SimFrame> f = runner->Next()) days[f->truth.run].push_back(agent::ToProto(f->frame));
  for (const auto& day : days) ASSERT_EQ(StreamAll(*client_, day).summary.frames_accepted, day.size());
  const Pose2 from = runner->TourEnd(1);
  v1::SuggestLooksRequest request;
  request.set_site_id("house");
  request.mutable_from()->set_x(from.x);
  request.mutable_from()->set_y(from.y);
  absl::StatusOr<v1::SuggestLooksResponse> suggested = objects_->SuggestLooks(request);
  ASSERT_TRUE(suggested.ok()) << suggested.status();
  ASSERT_GT(suggested->looks_size(), 0) << "two days of the house leave things seen from a side or two";
  EXPECT_LE(suggested->looks_size(), 5) << "the default";
  Eigen::Vector2d end(from.x, from.y);
  for (const v1::LookSuggestion& look : suggested->looks()) {
    EXPECT_GT(look.reasons_size(), 0);
    EXPECT_FALSE(look.why().empty());
    EXPECT_FALSE(look.object().moves_on_its_own());
    EXPECT_GE(look.seen_from_share(), 0.0);
    EXPECT_LE(look.seen_from_share(), 1.0);
    EXPECT_GT(look.model_size(), 0u);
    ASSERT_GT(look.route_size(), 0);
    EXPECT_GT(look.approach_m() + look.look_m(), 0.0) << look.ShortDebugString();
    EXPECT_LT(std::hypot(look.route(0).x() - end.x(), look.route(0).y() - end.y()), 1.0)
        << "each route starts near where the last ended";
    end = {look.route(look.route_size() - 1).x(), look.route(look.route_size() - 1).y()};
  }
  // The robot drives them, going on with its day's session, and the server learns.
  const agent::LookPlan plan = agent::FitLooks(*suggested, 1e9);
  ASSERT_EQ(plan.objects.size(), static_cast<std::size_t>(suggested->looks_size()));
  ASSERT_TRUE(runner->StartLooks(1, plan.points).ok());
  std::vector<v1::SensorFrame> looks;
  while (std::optional<sim::SimFrame> f = runner->NextLook()) looks.push_back(agent::ToProto(f->frame));
  const Exchange driven = StreamAll(*client_, looks);
  EXPECT_EQ(driven.summary.frames_accepted, looks.size());
  int learned = 0;
  for (const v1::PerceptionEvent& e : driven.events) {
    learned += e.has_recognition() && !e.recognition().provisional();
    EXPECT_FALSE(e.has_frame_rejected()) << e.frame_rejected().reason();
  }
  EXPECT_GT(learned, 0) << "going round things it had seen from one side, it sees them again";
  const agent::LookPlan none = agent::FitLooks(*suggested, 0.0);
  EXPECT_TRUE(none.points.empty()) << "no budget, no looks";
}

// Refining with hindsight through the RPC: what it reports is what it did (a SPLIT event
// per object split off, a MERGED per join, each moved observation in an object that
// exists), and a second refinement, after a restart, finds nothing left to split.
TEST_F(ObjectsService, RefiningReportsWhatItChangedAndASecondRefinementSplitsNothing) {
  // Bars low enough that the house's laser views make joins (at the defaults they make
  // about one in five seeds of eight days), so that there is something to report.
  Restart({"--refine-join-likeness", "0.05", "--refine-join-ratio", "1"});
  for (const auto& day : Days(3, 4)) ASSERT_EQ(StreamAll(*client_, day).summary.frames_accepted, day.size());
  absl::StatusOr<v1::RefineResponse> refined = objects_->Refine("house");
  ASSERT_TRUE(refined.ok()) << refined.status();
  EXPECT_GT(refined->observations(), 0u);
  int splits = 0, merges = 0;
  for (const v1::ObjectEvent& e : refined->events()) {
    splits += e.kind() == v1::ObjectEvent::KIND_SPLIT;
    merges += e.kind() == v1::ObjectEvent::KIND_MERGED;
    if (e.kind() == v1::ObjectEvent::KIND_SPLIT) {
      ASSERT_EQ(e.related_object_ids_size(), 1);
      EXPECT_NE(e.related_object_ids(0), e.object().object_id());
    }
  }
  EXPECT_EQ(splits, static_cast<int>(refined->parts_split_off()));
  EXPECT_EQ(merges, static_cast<int>(refined->merges()));
  EXPECT_GT(refined->merges(), 0u) << "at such bars some objects are joined";
  EXPECT_GE(refined->parts_split_off(), refined->objects_split());
  for (const v1::MovedObservation& m : refined->moved()) {
    EXPECT_TRUE(objects_->GetObject("house", m.object_id(), 1).ok()) << "object " << m.object_id();
  }
  std::cout << refined->observations() << " observations: " << refined->objects_split() << " split into "
            << refined->parts_split_off() << " more, " << refined->merges() << " merged, "
            << refined->cpu_seconds() << " s\n";
  Restart();
  absl::StatusOr<v1::RefineResponse> again = objects_->Refine("house");
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->objects_split(), 0u) << "what was split stays apart, and nothing else was seen twice at once";
  EXPECT_EQ(objects_->Refine("nowhere").status().code(), absl::StatusCode::kNotFound);
}

// Asking through the RPCs: questions come with their objects, a picture of the map round
// them and an id that AnswerQuestion takes back; an answer is applied, stored and holds
// after a restart; bad answers get clear statuses.
TEST_F(ObjectsService, QuestionsComeWithPicturesAndTheirAnswersHoldAfterARestart) {
  for (const auto& day : Days(3, 4)) ASSERT_EQ(StreamAll(*client_, day).summary.frames_accepted, day.size());
  v1::ListQuestionsRequest request;
  request.set_site_id("house");
  request.set_max_results(20);
  request.set_with_pictures(true);
  absl::StatusOr<v1::ListQuestionsResponse> asked = objects_->ListQuestions(request);
  ASSERT_TRUE(asked.ok()) << asked.status();
  ASSERT_GT(asked->questions_size(), 0) << "four days of the house leave things to ask about";
  std::set<uint64_t> about;
  const v1::Question* same = nullptr;
  const v1::Question* name = nullptr;
  for (const v1::Question& q : asked->questions()) {
    EXPECT_FALSE(q.why().empty());
    EXPECT_EQ(q.picture_png().substr(1, 3), "PNG") << q.question_id();
    EXPECT_TRUE(about.insert(q.object().object_id()).second) << "one question about an object at a time";
    if (q.kind() == v1::Question::KIND_SAME_THING) {
      EXPECT_TRUE(about.insert(q.other().object_id()).second);
      if (same == nullptr) same = &q;
    } else if (name == nullptr) {
      name = &q;
    }
  }
  ASSERT_NE(name, nullptr) << "things seen five times or more have no name yet";
  absl::StatusOr<v1::AnswerQuestionResponse> named = objects_->AnswerQuestion("house", name->question_id(), "armchair");
  ASSERT_TRUE(named.ok()) << named.status();
  ASSERT_FALSE(named->events().empty());
  EXPECT_EQ(named->events(0).kind(), v1::ObjectEvent::KIND_LABELLED);
  const uint64_t armchair = name->object().object_id();
  auto code = [](const absl::Status& s) { return s.code(); };
  EXPECT_EQ(code(objects_->AnswerQuestion("house", name->question_id(), "different").status()),
            absl::StatusCode::kInvalidArgument) << "a what-is-it takes a name";
  EXPECT_EQ(code(objects_->AnswerQuestion("house", "same:1", "same").status()), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(code(objects_->AnswerQuestion("nowhere", name->question_id(), "chair").status()), absl::StatusCode::kNotFound);
  uint64_t apart_a = 0, apart_b = 0;
  if (same != nullptr) {
    apart_a = same->object().object_id();
    apart_b = same->other().object_id();
    ASSERT_TRUE(objects_->AnswerQuestion("house", same->question_id(), "different").ok());
    EXPECT_EQ(code(objects_->AnswerQuestion("house", same->question_id(), "maybe").status()),
              absl::StatusCode::kInvalidArgument);
  }
  Restart();
  absl::StatusOr<v1::ObjectDetail> kept = objects_->GetObject("house", armchair, 1);
  ASSERT_TRUE(kept.ok()) << kept.status();
  EXPECT_EQ(kept->summary().label(), "armchair");
  request.set_with_pictures(false);
  absl::StatusOr<v1::ListQuestionsResponse> again = objects_->ListQuestions(request);
  ASSERT_TRUE(again.ok()) << again.status();
  for (const v1::Question& q : again->questions()) {
    EXPECT_NE(q.object().object_id(), armchair) << "named: not asked again";
    EXPECT_TRUE(q.picture_png().empty()) << "no picture unless asked";
    if (apart_a != 0) {
      const std::set<uint64_t> pair{q.object().object_id(), q.other().object_id()};
      EXPECT_NE(pair, (std::set<uint64_t>{apart_a, apart_b})) << "answered different: not asked again";
    }
  }
  request.set_max_results(21);
  EXPECT_EQ(code(objects_->ListQuestions(request).status()), absl::StatusCode::kInvalidArgument);
}

TEST_F(ObjectsService, TracksStillOpenWhenAStreamEndsAreEndedAndLearned) {
  const auto days = Days(5, 2);
  ASSERT_EQ(StreamAll(*client_, days[0]).summary.frames_accepted, days[0].size());
  // Stop the next day half way round the house, with moved things in view: on the day
  // that makes the map nothing is new but the person.
  std::vector<v1::SensorFrame> half(days[1].begin(), days[1].begin() + days[1].size() / 2);
  const Exchange exchange = StreamAll(*client_, half);
  std::set<uint64_t> started, ended;
  std::size_t last_answer = 0;
  for (std::size_t i = 0; i < exchange.events.size(); ++i) {
    const v1::PerceptionEvent& e = exchange.events[i];
    if (e.has_frame_accepted()) last_answer = i;
    if (e.has_track_started()) started.insert(e.track_started().track_id());
    if (e.has_track_ended()) ended.insert(e.track_ended().track_id());
  }
  EXPECT_EQ(ended, started) << "every track ends with its stream";
  bool learned_after_last_frame = false;
  for (std::size_t i = last_answer + 1; i < exchange.events.size(); ++i) {
    learned_after_last_frame |= exchange.events[i].has_recognition();
  }
  EXPECT_TRUE(learned_after_last_frame) << "the tracks open at the end were learned and reported";
}

TEST_F(ObjectsService, AWatcherReceivesNewAndLabelledEvents) {
  std::atomic<int> fresh{0}, labelled{0};
  std::atomic<bool> done{false};
  grpc::ClientContext context;
  std::thread watcher([&] {
    objects_->WatchEvents("house", [&](const v1::ObjectEvent& e) {
      fresh += e.kind() == v1::ObjectEvent::KIND_NEW || e.kind() == v1::ObjectEvent::KIND_SPLIT;
      labelled += e.kind() == v1::ObjectEvent::KIND_LABELLED;
      return !done;
    }, &context).IgnoreError();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the watch is in place
  const auto days = Days(3, 1);
  StreamAll(*client_, days[0]);
  const std::vector<v1::ObjectSummary> listed = All(*objects_, "house");
  ASSERT_FALSE(listed.empty());
  ASSERT_TRUE(objects_->LabelObject("house", listed.front().object_id(), "sofa").ok());
  for (int wait = 0; wait < 50 && labelled == 0; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  done = true;
  context.TryCancel();
  watcher.join();
  EXPECT_GE(fresh.load(), static_cast<int>(listed.size())) << "each object still known was announced (NEW or SPLIT)";
  EXPECT_EQ(labelled.load(), 1);
}

TEST(ObjectsServiceLimits, AWatcherThatFallsBehindIsEndedWithResourceExhausted) {
  TempDir dir;
  auto server = ServerProcess::Start(dir.File("data"), {"--watch-queue", "1"});
  ASSERT_TRUE(server.ok()) << server.status();
  client::SemapClient client((*server)->address());
  client::ObjectsClient objects(client.channel(), (*server)->address());
  ASSERT_TRUE(client.CreateMap("house", "", 0.0).ok());
  StreamAll(client, Days(3, 1)[0]);
  const std::vector<v1::ObjectSummary> listed = All(objects, "house");
  ASSERT_GE(listed.size(), 2u);
  absl::Status ended;
  std::thread watcher([&] { ended = objects.WatchEvents("house", [](const v1::ObjectEvent&) { return true; }); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // One name on two objects: LABELLED and MERGED at once, more than a queue of one holds.
  ASSERT_TRUE(objects.LabelObject("house", listed[0].object_id(), "chair").ok());
  ASSERT_TRUE(objects.LabelObject("house", listed[1].object_id(), "chair").ok());
  watcher.join();
  EXPECT_EQ(ended.code(), absl::StatusCode::kResourceExhausted) << ended;
  EXPECT_THAT(std::string(ended.message()), HasSubstr("fell too far behind"));
  EXPECT_EQ(All(objects, "house").size(), listed.size() - 1) << "and the merge happened regardless";
}

TEST_F(ObjectsService, BadQueriesGetClearStatuses) {
  auto code = [](const absl::Status& s) { return s.code(); };
  v1::ListObjectsRequest list;
  list.set_site_id("nowhere");
  EXPECT_EQ(code(objects_->ListObjects(list).status()), absl::StatusCode::kNotFound);
  list.set_site_id("house");
  list.set_page_size(5000);
  EXPECT_EQ(code(objects_->ListObjects(list).status()), absl::StatusCode::kInvalidArgument);
  list.set_page_size(0);
  list.set_page_token("not-a-token");
  EXPECT_EQ(code(objects_->ListObjects(list).status()), absl::StatusCode::kInvalidArgument);
  list.clear_page_token();
  list.set_label_filter(static_cast<v1::ListObjectsRequest::LabelFilter>(9));
  EXPECT_EQ(code(objects_->ListObjects(list).status()), absl::StatusCode::kInvalidArgument) << "label_filter 9";
  list.set_label_filter(v1::ListObjectsRequest::LABEL_FILTER_ANY);
  list.set_seen_since(std::nan(""));
  EXPECT_EQ(code(objects_->ListObjects(list).status()), absl::StatusCode::kInvalidArgument) << "seen_since nan";
  list.set_seen_since(0);
  list.mutable_region()->mutable_min()->set_x(5);
  EXPECT_EQ(code(objects_->ListObjects(list).status()), absl::StatusCode::kInvalidArgument);

  absl::StatusOr<v1::ObjectDetail> unknown = objects_->GetObject("house", 12345);
  EXPECT_EQ(code(unknown.status()), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(unknown.status().message()), HasSubstr("object 12345"));
  EXPECT_EQ(code(objects_->GetObject("house", 0).status()), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(code(objects_->GetObject("nowhere", 1).status()), absl::StatusCode::kNotFound);

  v1::WhereIsRequest where;
  where.set_site_id("house");
  EXPECT_EQ(code(objects_->WhereIs(where).status()), absl::StatusCode::kInvalidArgument);
  where.set_label("red armchair");
  where.set_max_results(51);
  EXPECT_EQ(code(objects_->WhereIs(where).status()), absl::StatusCode::kInvalidArgument) << "max_results 51";
  where.set_max_results(0);
  absl::StatusOr<v1::WhereIsResponse> nameless = objects_->WhereIs(where);
  EXPECT_EQ(code(nameless.status()), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(nameless.status().message()), HasSubstr("no object is named 'red armchair'"));

  v1::ObjectsNearRequest near;
  near.set_site_id("house");
  EXPECT_EQ(code(objects_->ObjectsNear(near).status()), absl::StatusCode::kInvalidArgument) << "radius 0";
  near.set_radius(2);
  near.mutable_point()->set_x(std::nan(""));
  EXPECT_EQ(code(objects_->ObjectsNear(near).status()), absl::StatusCode::kInvalidArgument);
  near.mutable_point()->set_x(0);
  near.set_radius(5000);
  EXPECT_EQ(code(objects_->ObjectsNear(near).status()), absl::StatusCode::kInvalidArgument) << "radius 5000";
  near.set_radius(2);
  near.set_max_results(5000);
  EXPECT_EQ(code(objects_->ObjectsNear(near).status()), absl::StatusCode::kInvalidArgument) << "max_results 5000";
  EXPECT_EQ(code(objects_->LabelObject("house", 0, "x").status()), absl::StatusCode::kInvalidArgument);

  v1::SuggestLooksRequest looks;
  looks.set_site_id("nowhere");
  EXPECT_EQ(code(objects_->SuggestLooks(looks).status()), absl::StatusCode::kNotFound);
  looks.set_site_id("house");
  EXPECT_EQ(code(objects_->SuggestLooks(looks).status()), absl::StatusCode::kFailedPrecondition) << "nothing mapped";
  looks.set_max_results(51);
  EXPECT_EQ(code(objects_->SuggestLooks(looks).status()), absl::StatusCode::kInvalidArgument) << "max_results 51";
  looks.set_max_results(0);
  looks.mutable_from()->set_y(std::nan(""));
  EXPECT_EQ(code(objects_->SuggestLooks(looks).status()), absl::StatusCode::kInvalidArgument) << "from.y nan";
  looks.mutable_from()->set_y(1e300);
  EXPECT_EQ(code(objects_->SuggestLooks(looks).status()), absl::StatusCode::kInvalidArgument) << "from.y 1e300";

  EXPECT_EQ(code(objects_->LabelObject("house", 7, "x").status()), absl::StatusCode::kNotFound);
  StreamAll(*client_, Days(3, 1)[0]);
  const uint64_t some = All(*objects_, "house").front().object_id();
  absl::StatusOr<v1::ObjectSummary> long_name = objects_->LabelObject("house", some, std::string(129, 'x'));
  EXPECT_EQ(code(long_name.status()), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(long_name.status().message()), HasSubstr("at most 128"));
  EXPECT_EQ(code(objects_->LabelObject("house", some, "tab\there").status()), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(code(objects_->WatchEvents("nowhere", [](const auto&) { return true; })), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace semap::testing
