#include "eval/live_experiment.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/objects_client.h"
#include "client/semap_client.h"
#include "eval/live_truth.h"
#include "eval/live_small_things.h"
#include "robot-agent/frame_to_proto.h"
#include "robot-agent/look_again.h"
#include "robot-agent/sim/truth_mapping.h"

namespace semap::eval {
namespace {

struct SeedResult {
  LiveCounts counts;
  int where_is_objects = 0, where_is_within = 0;
  double where_is_worst_m = 0.0;
  std::vector<std::pair<double, double>> learned_per_run;  // (run, live objects / distinct so far)
  std::vector<LearnedObservation> observations;
  std::vector<std::vector<std::string>> where_is_rows;  // object, type, truth, answer, error
  // Live objects mostly of the walking person, and how many of them ListObjects lists by
  // default (things that move on their own are not objects to find: none should be); and
  // the other live objects it leaves out (those the cue took for walkers: none should be).
  int walker_objects = 0, walker_objects_listed = 0, thing_objects_hidden = 0;
  // Of the scored things that were moved at least once: how many WhereIs finds within the
  // tolerance by its first place or one of its first three candidates (a thing seen gone).
  int moved_objects = 0, moved_found_top3 = 0;
  // Looking again: metres and minutes driven, and looks made, over all days.
  double look_metres = 0.0, look_minutes = 0.0;
  int looks = 0;
  // Refining with hindsight, over all days: objects split off, pairs joined, CPU seconds.
  int refine_splits = 0, refine_merges = 0;
  double refine_cpu_s = 0.0;
  // ...each judged against the truth (JudgeRefinement).
  int refine_splits_right = 0, refine_splits_wrong = 0, refine_splits_unknown = 0;
  int refine_merges_right = 0, refine_merges_wrong = 0, refine_merges_unknown = 0;
  // Asking, over all days: questions asked, answers given (same, different; the rest names).
  int questions_asked = 0, answers = 0, answers_same = 0, answers_different = 0;
  // The small things on tops, apart (LiveOptions::small_things).
  std::vector<SmallThingWhereIs> small_where_is;
  SmallThingScores small;
};

// Whether WhereIs's first place, or one of its first `candidates` candidates' last place,
// lies within `tolerance` of `truth`.
bool FoundAmongFirst(const v1::WhereIsResponse& answer, const Eigen::Vector2d& truth, int candidates,
                     double tolerance) {
  const auto near = [&](const v1::Point2D& p) { return std::hypot(p.x() - truth.x(), p.y() - truth.y()) <= tolerance; };
  if (answer.places_size() > 0 && near(answer.places(0).position())) return true;
  for (int k = 0; k < answer.candidates_size() && k < candidates; ++k) {
    if (near(answer.candidates(k).object().last_position())) return true;
  }
  return false;
}

std::string CandidatesText(const v1::Recognition& recognition) {
  std::vector<std::string> parts;
  for (const v1::RecognitionCandidate& c : recognition.candidates()) {
    parts.push_back(absl::StrCat(c.object_id(), ":", c.likeness(), ":", c.where_it_was() ? 1 : 0, ":", c.colour_likeness()));
  }
  return absl::StrJoin(parts, ";");
}

// What a run's stream told: the tracks' views and what learning made of them.
struct RunLog {
  std::map<TrackKey, uint32_t> views;
  std::map<TrackKey, Eigen::Vector2d> last_detection;  // map frame
  std::vector<LearnedObservation> learned;
};

absl::Status StreamRun(client::SemapClient& client, const std::vector<sim::SimFrame>& frames, int run,
                       TrackTruth& truth, RunLog& log) {
  std::size_t next = 0;
  const std::string session = frames.front().frame.session_id;
  for (const sim::SimFrame& f : frames) truth.Frame(session, f.frame.sequence, f.truth);
  const client::StreamSummary summary = client::StreamFrames(
      *client.channel(),
      [&]() -> std::optional<v1::SensorFrame> {
        if (next >= frames.size()) return std::nullopt;
        return agent::ToProto(frames[next++].frame);
      },
      [&](const v1::PerceptionEvent& e) {
        if (e.has_detection()) {
          const Eigen::Vector2d centroid(e.detection().centroid().x(), e.detection().centroid().y());
          truth.Detection(session, e.detection().sequence(), e.detection().track_id(), centroid);
          log.last_detection[{session, e.detection().track_id()}] = centroid;
        } else if (e.has_track_ended()) {
          log.views[{session, e.track_ended().track_id()}] = e.track_ended().views();
        } else if (e.has_recognition() && !e.recognition().provisional() && e.recognition().object_id() != 0) {
          LearnedObservation o;
          o.track = {session, e.recognition().track_id()};
          o.run = run;
          o.object = e.recognition().object_id();
          o.is_new = e.recognition().is_new();
          o.score = e.recognition().score();
          o.recognised = e.recognition().recognised_object_id();
          o.rule = e.recognition().rule();
          o.candidates = CandidatesText(e.recognition());
          log.learned.push_back(o);
        }
      });
  if (!summary.status.ok()) return summary.status;
  return absl::OkStatus();
}

// Every live object (`include_moving`: things that move on their own too, as the scores
// want), or what a client sees by default.
absl::StatusOr<std::vector<v1::ObjectSummary>> LiveObjects(client::ObjectsClient& objects, const std::string& site,
                                                           bool include_moving = true) {
  v1::ListObjectsRequest request;
  request.set_site_id(site);
  request.set_include_moving(include_moving);
  return objects.ListObjects(request);
}

absl::Status ScoreWalker(client::ObjectsClient& objects, const std::string& site, std::optional<int32_t> walker,
                         const std::vector<v1::ObjectSummary>& live, const std::vector<LearnedObservation>& learned,
                         SeedResult& out) {
  if (!walker) return absl::OkStatus();
  const std::set<uint64_t> of_walker = ObjectsMostlyOf(learned, *walker);
  absl::StatusOr<std::vector<v1::ObjectSummary>> listed = LiveObjects(objects, site, false);
  if (!listed.ok()) return listed.status();
  for (const v1::ObjectSummary& o : live) out.walker_objects += of_walker.contains(o.object_id());
  std::set<uint64_t> shown;
  for (const v1::ObjectSummary& o : *listed) {
    out.walker_objects_listed += of_walker.contains(o.object_id());
    shown.insert(o.object_id());
  }
  // The cost of the cue: objects mostly of things standing still that a listing leaves out.
  const std::set<uint64_t> of_things = ObjectsMostlyOfThingsBut(learned, *walker);
  for (const v1::ObjectSummary& o : live) {
    out.thing_objects_hidden += of_things.contains(o.object_id()) && !shown.contains(o.object_id());
  }
  return absl::OkStatus();
}

// Each learned id (or the one a refinement moved it to) resolved to the object it is part
// of now (0: forgotten).
void ResolveObjects(client::ObjectsClient& objects, const std::string& site, std::vector<LearnedObservation>& learned) {
  std::map<uint64_t, uint64_t> resolved;
  for (LearnedObservation& o : learned) {
    const uint64_t id = o.refined_object != 0 ? o.refined_object : o.object;
    auto [it, fresh] = resolved.try_emplace(id, 0);
    if (fresh) {
      absl::StatusOr<v1::ObjectDetail> detail = objects.GetObject(site, id, 1);
      if (detail.ok()) it->second = detail->summary().object_id();
    }
    o.live_object = it->second;
  }
}

// The run from which each object stood where it stands in the last run.
std::map<int32_t, int> LastMoveRuns(const sim::ScenarioRunner& runner) {
  std::map<int32_t, int> since;
  std::map<int32_t, Pose2> where;
  const double moved_m = 0.05;
  for (std::size_t r = 0; r < runner.runs().size(); ++r) {
    for (const sim::Placed& p : runner.runs()[r].objects) {
      auto it = where.find(p.id);
      if (it == where.end() || std::hypot(it->second.x - p.pose.x, it->second.y - p.pose.y) > moved_m) {
        since[p.id] = static_cast<int>(r);
      }
      where[p.id] = p.pose;
    }
  }
  return since;
}

// The run each object first stood in.
std::map<int32_t, int> FirstRuns(const sim::ScenarioRunner& runner) {
  std::map<int32_t, int> first;
  for (std::size_t r = 0; r < runner.runs().size(); ++r) {
    for (const sim::Placed& p : runner.runs()[r].objects) first.try_emplace(p.id, static_cast<int>(r));
  }
  return first;
}

// A searcher looks at this many candidates of a thing seen gone (issue 27: the true place
// among the first three).
constexpr int kSearchedCandidates = 3;

void ScoreWhereIs(const LiveOptions& options, client::ObjectsClient& objects, const std::string& site,
                  const sim::ScenarioRunner& runner, const std::vector<LearnedObservation>& learned, SeedResult& out) {
  const std::map<int32_t, uint64_t> object_of = ObjectOfTruth(learned);
  const std::map<int32_t, int> since = LastMoveRuns(runner), first_run = FirstRuns(runner);
  // The truth is in the world frame; the map frame is the dock's (the first session's).
  const Pose2 map_from_world = runner.world().dock.Inverse();
  for (const sim::Placed& world_placed : runner.runs().back().objects) {
    const sim::Placed p{world_placed.id, world_placed.type, map_from_world * world_placed.pose};
    const bool seen_since_move = std::any_of(learned.begin(), learned.end(), [&](const LearnedObservation& o) {
      return o.truth == p.id && o.run >= since.at(p.id);
    });
    if (!seen_since_move) continue;
    ++out.where_is_objects;
    // Moved: it stood elsewhere in an earlier run (not one brought in and left there).
    const bool moved = since.at(p.id) > first_run.at(p.id);
    out.moved_objects += moved;
    auto it = object_of.find(p.id);
    std::vector<std::string> row{absl::StrCat(p.id), p.type->name, absl::StrCat(p.pose.x), absl::StrCat(p.pose.y),
                                 absl::StrCat(it == object_of.end() ? 0 : it->second), "", "", ""};
    const bool small = world_placed.type->small;
    if (small) out.small_where_is.push_back({p.id});
    if (it == object_of.end()) {
      out.where_is_rows.push_back(row);
      continue;
    }
    v1::WhereIsRequest request;
    request.set_site_id(site);
    request.set_object_id(it->second);
    absl::StatusOr<v1::WhereIsResponse> answer = objects.WhereIs(request);
    if (!answer.ok() || answer->places_size() == 0) {
      out.where_is_rows.push_back(row);
      continue;
    }
    if (moved) {
      out.moved_found_top3 += FoundAmongFirst(*answer, {p.pose.x, p.pose.y}, kSearchedCandidates, options.where_is_tolerance_m);
    }
    const double error =
        std::hypot(answer->places(0).position().x() - p.pose.x, answer->places(0).position().y() - p.pose.y);
    row[5] = absl::StrCat(answer->places(0).position().x());
    row[6] = absl::StrCat(answer->places(0).position().y());
    row[7] = absl::StrCat(error);
    out.where_is_rows.push_back(row);
    if (small) out.small_where_is.back() = {p.id, error, OnItsSurface(*answer, world_placed.elevation_m)};
    out.where_is_worst_m = std::max(out.where_is_worst_m, error);
    out.where_is_within += error <= options.where_is_tolerance_m;
  }
}

// LiveOptions::scenario's runs.
sim::ScenarioOptions LiveScenario(const std::string& name, uint64_t seed, int runs) {
  sim::ScenarioOptions scenario = sim::HouseDays(seed, runs);
  if (name == kThesisLiveScenario) {
    scenario.world = "thesis-room";
    scenario.moved_per_run = 4;
    scenario.added_per_run = 0;
    scenario.removed_per_run = 0;
    scenario.person = false;
  }
  return scenario;
}

sim::ScenarioOptions SeedScenario(const LiveOptions& options, uint64_t seed, const std::string& site) {
  sim::ScenarioOptions scenario = LiveScenario(options.scenario, seed, options.runs);
  scenario.laser_rate_hz = options.laser_rate_hz;
  scenario.rgbd_rate_hz = options.rgbd_rate_hz;
  scenario.camera.width = options.rgbd_width;
  scenario.camera.height = options.rgbd_height;
  scenario.small_things = options.small_things;
  if (options.camera_height_m) scenario.camera.mount_z_m = *options.camera_height_m;
  if (options.camera_tilt_deg) scenario.camera.tilt_down_deg = *options.camera_tilt_deg;
  if (options.own_poses) scenario.own_localiser = sim::ScenarioOptions::OwnLocaliser{};
  scenario.camera_only_from_run = options.camera_only_from_run;
  scenario.site_id = site;
  return scenario;
}

// The frames of run `run`, `pending` first (then the first of the next run); notes the
// walking person's truth id.
std::vector<sim::SimFrame> TakeRun(sim::ScenarioRunner& runner, int run, std::optional<sim::SimFrame>& pending,
                                   std::optional<int32_t>& walker) {
  std::vector<sim::SimFrame> frames;
  while (pending && pending->truth.run == run) {
    pending->truth.pixel_ids.clear();  // scored by the laser's detections: not needed
    for (const sim::ObjectTruth& o : pending->truth.objects) {
      if (o.type == "person") walker = o.id;
    }
    frames.push_back(std::move(*pending));
    pending = runner.Next();
  }
  return frames;
}

// After run `run`'s tour: the looks the server suggests within the budget, driven and
// streamed as the agent's --look-again does, booked in the result. Never after the tour
// that made the map: that session learns nothing (what stands in it is structure), and
// a look going on with it would grow the map from odometry alone.
absl::Status LookAgain(const LiveOptions& options, client::SemapClient& client, client::ObjectsClient& objects,
                       sim::ScenarioRunner& runner, int run, TrackTruth& truth, RunLog& log, SeedResult& result) {
  absl::StatusOr<agent::SimulatedLooks> looks =
      agent::StartSimulatedLooks(objects, runner, static_cast<std::size_t>(run), options.look_again);
  if (!looks.ok()) return looks.status();
  if (looks->frames == 0) return absl::OkStatus();
  std::vector<sim::SimFrame> frames;
  while (std::optional<sim::SimFrame> f = runner.NextLook()) {
    f->truth.pixel_ids.clear();
    frames.push_back(std::move(*f));
  }
  result.look_metres += looks->plan.metres;
  result.look_minutes += static_cast<double>(frames.size()) / options.laser_rate_hz / 60.0;
  result.looks += static_cast<int>(looks->plan.objects.size());
  const std::size_t before = log.learned.size();
  absl::Status streamed = StreamRun(client, frames, run, truth, log);
  for (std::size_t i = before; i < log.learned.size(); ++i) log.learned[i].looking = true;
  return streamed;
}

// What each live object's observations are of, as the truth says (object -> truth -> count).
using TruthsOf = std::map<uint64_t, std::map<int32_t, int>>;
TruthsOf TruthsByObject(const std::vector<LearnedObservation>& learned, const TrackTruth& truth) {
  TruthsOf of;
  for (const LearnedObservation& o : learned) {
    if (const int32_t t = truth.ObjectOf(o.track); t >= 0 && o.live_object != 0) ++of[o.live_object][t];
  }
  return of;
}

// A refinement's merges and splits judged against the truth: a merge is right when both
// objects were mostly of one true object, a split when what it moved was mostly of
// another true object than what stayed. Unknown when either side's truth is.
void JudgeRefinement(const v1::RefineResponse& refined, const TruthsOf& before, const TrackTruth& truth,
                     SeedResult& result) {
  auto most = [&](uint64_t id) {
    auto it = before.find(id);
    return it == before.end() ? -1 : MostOf(it->second);
  };
  std::map<uint64_t, std::map<int32_t, int>> moved_to;  // new object -> truths moved to it
  for (const v1::MovedObservation& m : refined.moved()) {
    if (const int32_t t = truth.ObjectOf({m.session_id(), m.track_id()}); t >= 0) ++moved_to[m.object_id()][t];
  }
  for (const v1::ObjectEvent& e : refined.events()) {
    if (e.related_object_ids_size() != 1) continue;
    const uint64_t object = e.object().object_id(), other = e.related_object_ids(0);
    if (e.kind() == v1::ObjectEvent::KIND_MERGED) {
      const int32_t a = most(object), b = most(other);
      (a < 0 || b < 0 ? result.refine_merges_unknown : a == b ? result.refine_merges_right : result.refine_merges_wrong)++;
    } else if (e.kind() == v1::ObjectEvent::KIND_SPLIT) {
      std::map<int32_t, int> stayed = before.count(other) ? before.at(other) : std::map<int32_t, int>{};
      for (const auto& [t, n] : moved_to[object]) stayed[t] -= n;
      const int32_t went = MostOf(moved_to[object]), kept = MostOf(stayed);
      (went < 0 || kept < 0 ? result.refine_splits_unknown : went != kept ? result.refine_splits_right : result.refine_splits_wrong)++;
    }
  }
}

// The day's refinement: observations a split moved are booked under their new object (a
// merge is followed at the end, through GetObject's lineage), and what it did is judged.
absl::Status RefineDay(client::ObjectsClient& objects, const std::string& site, const TrackTruth& truth, RunLog& log,
                       SeedResult& result) {
  ResolveObjects(objects, site, log.learned);
  const TruthsOf before = TruthsByObject(log.learned, truth);
  absl::StatusOr<v1::RefineResponse> refined = objects.Refine(site);
  if (!refined.ok()) return refined.status();
  std::map<TrackKey, uint64_t> moved;
  for (const v1::MovedObservation& m : refined->moved()) moved[{m.session_id(), m.track_id()}] = m.object_id();
  for (LearnedObservation& o : log.learned) {
    if (auto it = moved.find(o.track); it != moved.end()) o.refined_object = it->second;
  }
  result.refine_splits += static_cast<int>(refined->parts_split_off());
  result.refine_merges += static_cast<int>(refined->merges());
  result.refine_cpu_s += refined->cpu_seconds();
  JudgeRefinement(*refined, before, truth, result);
  return absl::OkStatus();
}

// The simulator's truth as a person knows it: what each true object is called.
std::map<int32_t, std::string> TrueNames(const sim::ScenarioRunner& runner) {
  std::map<int32_t, std::string> names;
  for (const auto& run : runner.runs()) {
    for (const sim::Placed& p : run.objects) names.try_emplace(p.id, absl::StrCat(p.type->name, " ", p.id));
  }
  return names;
}

// A person's answer from the truth, or nothing when they could not tell (an object of
// no known truth).
std::optional<std::string> TrueAnswer(const v1::Question& q, const TruthsOf& truths,
                                      const std::map<int32_t, std::string>& names) {
  auto most = [&](uint64_t id) {
    auto it = truths.find(id);
    return it == truths.end() ? -1 : MostOf(it->second);
  };
  const int32_t of_object = most(q.object().object_id());
  if (of_object < 0) return std::nullopt;
  if (q.kind() == v1::Question::KIND_WHAT_IS_IT) {
    auto name = names.find(of_object);
    return name == names.end() ? std::nullopt : std::optional<std::string>(name->second);
  }
  const int32_t of_other = most(q.other().object_id());
  if (of_other < 0) return std::nullopt;
  return std::string(of_object == of_other ? "same" : "different");
}

// The simulated user of --answers-per-day: answers the questions the service asks, at
// most `per_day`, from the truth. The truth reaches the server only through these answers.
absl::Status AnswerDay(const LiveOptions& options, client::ObjectsClient& objects, const std::string& site,
                       const TrackTruth& truth, const std::map<int32_t, std::string>& names, RunLog& log,
                       SeedResult& result) {
  ResolveObjects(objects, site, log.learned);
  const TruthsOf truths = TruthsByObject(log.learned, truth);
  v1::ListQuestionsRequest request;
  request.set_site_id(site);
  request.set_max_results(static_cast<uint32_t>(options.answers_per_day));
  absl::StatusOr<v1::ListQuestionsResponse> asked = objects.ListQuestions(request);
  if (!asked.ok()) return asked.status();
  for (const v1::Question& q : asked->questions()) {
    ++result.questions_asked;
    const std::optional<std::string> answer = TrueAnswer(q, truths, names);
    if (!answer) continue;
    absl::StatusOr<v1::AnswerQuestionResponse> answered = objects.AnswerQuestion(site, q.question_id(), *answer);
    if (!answered.ok() && answered.status().code() != absl::StatusCode::kFailedPrecondition) return answered.status();
    if (!answered.ok()) continue;  // e.g. two names: the person's earlier answers stand
    ++result.answers;
    result.answers_same += *answer == "same";
    result.answers_different += *answer == "different";
  }
  return absl::OkStatus();
}

// The true objects with a learned observation so far.
std::set<int32_t> DistinctSoFar(const RunLog& log, const TrackTruth& truth) {
  std::set<int32_t> distinct;
  for (const LearnedObservation& o : log.learned) {
    if (truth.ObjectOf(o.track) >= 0) distinct.insert(truth.ObjectOf(o.track));
  }
  return distinct;
}

absl::StatusOr<SeedResult> RunSeed(const LiveOptions& options, uint64_t seed,
                                   const std::function<void(const std::string&)>& progress) {
  const std::string site = absl::StrCat("live-s", seed);
  client::SemapClient client(options.server);
  client::ObjectsClient objects(client.channel(), options.server);
  client.DeleteMap(site).IgnoreError();  // a site left by an earlier evaluation
  if (absl::StatusOr<v1::MapInfo> created = client.CreateMap(site, "semap-eval live", 0.0); !created.ok()) {
    return created.status();
  }
  absl::StatusOr<std::unique_ptr<sim::ScenarioRunner>> runner =
      sim::ScenarioRunner::Create(SeedScenario(options, seed, site));
  if (!runner.ok()) return runner.status();
  TrackTruth truth({});
  RunLog log;
  SeedResult result;
  std::optional<int32_t> walker;  // the walking person's truth id
  const std::map<int32_t, std::string> names = TrueNames(**runner);
  std::optional<sim::SimFrame> pending = (*runner)->Next();
  for (int run = 0; pending; ++run) {
    const std::vector<sim::SimFrame> frames = TakeRun(**runner, run, pending, walker);
    if (absl::Status s = StreamRun(client, frames, run, truth, log); !s.ok()) return s;
    if (options.look_again > 0 && run > 0) {  // the first tour makes the map: see LookAgain
      if (absl::Status s = LookAgain(options, client, objects, **runner, run, truth, log, result); !s.ok()) return s;
    }
    if (options.refine) {
      if (absl::Status s = RefineDay(objects, site, truth, log, result); !s.ok()) return s;
    }
    if (options.answers_per_day > 0 && run > 0) {  // the first tour learns nothing to ask about
      if (absl::Status s = AnswerDay(options, objects, site, truth, names, log, result); !s.ok()) return s;
    }
    absl::StatusOr<std::vector<v1::ObjectSummary>> live = LiveObjects(objects, site);
    if (!live.ok()) return live.status();
    const std::set<int32_t> distinct = DistinctSoFar(log, truth);
    result.learned_per_run.emplace_back(run + 1, distinct.empty() ? 0.0 : double(live->size()) / distinct.size());
    progress(absl::StrCat("seed ", seed, ": day ", run + 1, " of ", options.runs, ", ", live->size(),
                          " objects known, ", distinct.size(), " distinct seen"));
  }
  for (LearnedObservation& o : log.learned) {
    o.truth = truth.ObjectOf(o.track);
    o.views = log.views[o.track];
    o.last_detection = log.last_detection[o.track];
  }
  ResolveObjects(objects, site, log.learned);
  absl::StatusOr<std::vector<v1::ObjectSummary>> live = LiveObjects(objects, site);
  if (!live.ok()) return live.status();
  result.counts = CountLive(log.learned, static_cast<int>(live->size()), options.reobservation_views, walker);
  ScoreWhereIs(options, objects, site, **runner, log.learned, result);
  if (options.small_things > 0) {
    result.small = ScoreSmallThings(SmallThingIds(**runner), log.learned, result.small_where_is,
                                    options.where_is_tolerance_m, options.reobservation_views);
  }
  if (absl::Status s = ScoreWalker(objects, site, walker, *live, log.learned, result); !s.ok()) return s;
  result.observations = std::move(log.learned);
  return result;
}

void Summarise(const std::vector<SeedResult>& seeds, ExperimentOutput& out) {
  auto minmean = [&](const std::string& name, const std::function<double(const SeedResult&)>& value) {
    std::vector<double> values;
    for (const SeedResult& s : seeds) values.push_back(value(s));
    AddMinMeanMax("live_" + name, values, out.headline);
  };
  minmean("learned_per_distinct", [](const SeedResult& s) { return Share(s.counts.learned, s.counts.distinct); });
  minmean("corrupted_share", [](const SeedResult& s) { return Share(s.counts.corrupted, s.counts.learned); });
  minmean("duplicates", [](const SeedResult& s) { return s.counts.duplicates; });
  minmean("misattributed_share", [](const SeedResult& s) { return Share(s.counts.misattributed, s.counts.attributed); });
  minmean("join_rate", [](const SeedResult& s) { return Share(s.counts.joined, s.counts.reobservations); });
  minmean("join_rate_of_things",
          [](const SeedResult& s) { return Share(s.counts.joined_of_things, s.counts.reobservations_of_things); });
  minmean("where_is_within", [](const SeedResult& s) { return Share(s.where_is_within, s.where_is_objects); });
  minmean("walker_objects", [](const SeedResult& s) { return s.walker_objects; });
  minmean("walker_objects_listed", [](const SeedResult& s) { return s.walker_objects_listed; });
  minmean("thing_objects_hidden", [](const SeedResult& s) { return s.thing_objects_hidden; });
  minmean("moved_found_top3", [](const SeedResult& s) { return Share(s.moved_found_top3, s.moved_objects); });
  // Per day that may look: every day but the first, which makes the map.
  auto looking_days = [](const SeedResult& s) { return std::max<double>(1.0, s.learned_per_run.size() - 1.0); };
  minmean("look_metres_per_day", [&](const SeedResult& s) { return s.look_metres / looking_days(s); });
  minmean("look_minutes_per_day", [&](const SeedResult& s) { return s.look_minutes / looking_days(s); });
  out.headline["live_seeds"] = static_cast<double>(seeds.size());
}

void AddObservations(uint64_t seed, const std::vector<LearnedObservation>& observations, Table& table) {
  for (const LearnedObservation& o : observations) {
    table.rows.push_back({absl::StrCat(seed), o.track.first, absl::StrCat(o.track.second), absl::StrCat(o.run + 1),
                          absl::StrCat(o.views), absl::StrCat(o.truth), absl::StrCat(o.object),
                          absl::StrCat(o.live_object), o.is_new ? "1" : "0", absl::StrCat(o.score),
                          absl::StrCat(o.recognised), o.rule, absl::StrCat(o.last_detection.x()),
                          absl::StrCat(o.last_detection.y()), o.candidates, o.looking ? "1" : "0"});
  }
}

void AddRules(uint64_t seed, const std::vector<LearnedObservation>& observations, Table& table) {
  for (const auto& [rule, c] : CountRules(observations)) {
    table.rows.push_back({absl::StrCat(seed), rule, absl::StrCat(c.decisions), absl::StrCat(c.right),
                          absl::StrCat(c.wrong), absl::StrCat(c.unknown)});
  }
}

}  // namespace

absl::StatusOr<std::vector<ExperimentOutput>> RunLiveExperiment(
    const LiveOptions& options, const std::function<void(const std::string&)>& progress) {
  ExperimentOutput observations;
  observations.name = "live_observations";
  observations.table.header = {"seed",  "session", "track",  "day",     "views",
                               "truth", "object",  "object_now", "is_new", "score", "recognised", "rule", "x", "y", "candidates", "looking"};
  ExperimentOutput rules;
  rules.name = "live_rules";
  rules.table.header = {"seed", "rule", "decisions", "right", "wrong", "unknown"};
  ExperimentOutput where_is;
  where_is.name = "live_where_is";
  where_is.table.header = {"seed", "true_object", "type", "true_x", "true_y", "object", "answer_x", "answer_y",
                           "error_m"};
  ExperimentOutput out;
  out.name = "live";
  out.table.header = {"seed",       "observations", "distinct",       "learned",   "learned_per_distinct",
                      "corrupted",  "duplicates",   "reobservations", "joined",    "join_rate", "join_rate_of_things",
                      "where_is_objects", "where_is_within", "where_is_worst_m", "misattributed_share",
                      "walker_objects", "walker_objects_listed", "thing_objects_hidden", "moved_objects", "moved_found_top3",
                      "looks", "look_metres", "look_minutes", "refine_splits", "refine_merges", "refine_cpu_s",
                      "refine_splits_right", "refine_splits_wrong", "refine_splits_unknown",
                      "refine_merges_right", "refine_merges_wrong", "refine_merges_unknown",
                      "questions_asked", "answers", "answers_same", "answers_different"};
  Curves curve{"learned objects per distinct object seen, after each day", "day", "learned / distinct", {}, {}, 0.0,
               false};
  std::vector<SeedResult> seeds;
  std::vector<std::pair<uint64_t, SmallThingScores>> small;
  for (int k = 0; k < options.seeds; ++k) {
    const uint64_t seed = options.first_seed + static_cast<uint64_t>(k);
    absl::StatusOr<SeedResult> r = RunSeed(options, seed, progress);
    if (!r.ok()) return r.status();
    const LiveCounts& c = r->counts;
    out.table.rows.push_back({absl::StrCat(seed), absl::StrCat(c.observations), absl::StrCat(c.distinct),
                              absl::StrCat(c.learned), absl::StrCat(Share(c.learned, c.distinct)),
                              absl::StrCat(c.corrupted), absl::StrCat(c.duplicates), absl::StrCat(c.reobservations),
                              absl::StrCat(c.joined), absl::StrCat(Share(c.joined, c.reobservations)),
                              absl::StrCat(Share(c.joined_of_things, c.reobservations_of_things)),
                              absl::StrCat(r->where_is_objects), absl::StrCat(r->where_is_within),
                              absl::StrCat(r->where_is_worst_m),
                              absl::StrCat(Share(c.misattributed, c.attributed)), absl::StrCat(r->walker_objects),
                              absl::StrCat(r->walker_objects_listed), absl::StrCat(r->thing_objects_hidden), absl::StrCat(r->moved_objects),
                              absl::StrCat(r->moved_found_top3), absl::StrCat(r->looks),
                              absl::StrCat(r->look_metres), absl::StrCat(r->look_minutes),
                              absl::StrCat(r->refine_splits), absl::StrCat(r->refine_merges),
                              absl::StrCat(r->refine_cpu_s), absl::StrCat(r->refine_splits_right),
                              absl::StrCat(r->refine_splits_wrong), absl::StrCat(r->refine_splits_unknown),
                              absl::StrCat(r->refine_merges_right), absl::StrCat(r->refine_merges_wrong),
                              absl::StrCat(r->refine_merges_unknown), absl::StrCat(r->questions_asked),
                              absl::StrCat(r->answers), absl::StrCat(r->answers_same),
                              absl::StrCat(r->answers_different)});
    curve.names.push_back(absl::StrCat("seed ", seed));
    curve.lines.push_back(r->learned_per_run);
    AddObservations(seed, r->observations, observations.table);
    AddRules(seed, r->observations, rules.table);
    for (std::vector<std::string> row : r->where_is_rows) {
      row.insert(row.begin(), absl::StrCat(seed));
      where_is.table.rows.push_back(std::move(row));
    }
    small.emplace_back(seed, r->small);
    seeds.push_back(std::move(*r));
  }
  out.curves.push_back(std::move(curve));
  Summarise(seeds, out);
  std::vector<ExperimentOutput> outputs{std::move(out), std::move(observations), std::move(where_is), std::move(rules)};
  if (options.small_things > 0) outputs.push_back(SmallThingsOutput(small));
  return outputs;
}

}  // namespace semap::eval
