#include "client/object_commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/time/time.h"

namespace semap::client {
namespace {

int BadUsage(const std::string& problem) {
  std::cerr << "semap: " << problem << " (see semap --help)\n";
  return 2;
}

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// "42 s ago", "3.5 h ago": how long since a server time.
std::string Ago(double when) {
  if (when <= 0) return "never";
  const double s = std::max(0.0, Now() - when);
  std::ostringstream out;
  out << std::fixed << std::setprecision(s < 60 ? 0 : 1);
  if (s < 60) {
    out << s << " s ago";
  } else if (s < 3600) {
    out << s / 60 << " min ago";
  } else if (s < 86400) {
    out << s / 3600 << " h ago";
  } else {
    out << s / 86400 << " days ago";
  }
  return out.str();
}

std::string At(const v1::Point2D& p) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

std::string Name(const std::string& label) { return label.empty() ? "-" : "\"" + label + "\""; }

// "on a surface 0.76 m up, 0.78-0.90 m high": what a camera saw a thing stand on.
std::string StandsOn(const v1::Standing& standing) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  switch (standing.support()) {
    case v1::Standing::SUPPORT_FLOOR: out << "on the floor"; break;
    case v1::Standing::SUPPORT_SURFACE: out << "on a surface " << standing.support_height() << " m up"; break;
    default: out << "its foot not seen"; break;
  }
  out << ", " << standing.bottom() << "-" << standing.top() << " m high";
  return out.str();
}

void PrintObjects(const std::vector<v1::ObjectSummary>& objects) {
  if (objects.empty()) {
    std::cout << "no objects\n";
    return;
  }
  std::printf("%-8s %-24s %-18s %-16s %9s %7s\n", "ID", "LABEL", "LAST SEEN AT (m)", "WHEN", "SIGHTINGS", "MODELS");
  for (const v1::ObjectSummary& o : objects) {
    std::printf("%-8llu %-24s %-18s %-16s %9llu %7u%s%s\n", static_cast<unsigned long long>(o.object_id()),
                Name(o.label()).c_str(), o.has_position() ? At(o.last_position()).c_str() : "-",
                Ago(o.last_seen()).c_str(), static_cast<unsigned long long>(o.sighting_count()), o.model_count(),
                o.moves_on_its_own() ? "  moves on its own" : "",
                o.has_last_standing() ? ("  " + StandsOn(o.last_standing())).c_str() : "");
  }
}

void PrintPlaces(const google::protobuf::RepeatedPtrField<v1::Place>& places) {
  for (const v1::Place& p : places) {
    std::cout << "  " << (p.last_place() ? "last seen " : "usually   ") << At(p.position()) << ", "
              << Ago(p.last_seen()) << ", " << p.sightings() << " sighting(s), confidence " << std::fixed
              << std::setprecision(2) << p.confidence() << (p.seen_gone() ? ", seen gone since" : "") << "\n";
  }
}

bool ParseId(const std::string& text, uint64_t& id) { return absl::SimpleAtoi(text, &id) && id > 0; }

int ListCommand(ObjectsClient& objects, const ObjectCommand& c) {
  const std::string& site = c.words[1];
  std::vector<v1::ObjectSummary> found;
  if (c.near) {
    v1::ObjectsNearRequest request;
    request.set_site_id(site);
    request.mutable_point()->set_x((*c.near)[0]);
    request.mutable_point()->set_y((*c.near)[1]);
    request.set_radius((*c.near)[2]);
    request.set_include_moving(c.moving);
    absl::StatusOr<v1::ListObjectsResponse> near = objects.ObjectsNear(request);
    if (!near.ok()) return Fail(near.status());
    for (const v1::ObjectSummary& o : near->objects()) {
      const bool passes = (!c.labelled || !o.label().empty()) && (!c.unlabelled || o.label().empty()) &&
                          o.last_seen() >= c.since;
      if (passes) found.push_back(o);
    }
  } else {
    v1::ListObjectsRequest request;
    request.set_site_id(site);
    request.set_seen_since(c.since);
    request.set_include_moving(c.moving);
    if (c.labelled) request.set_label_filter(v1::ListObjectsRequest::LABEL_FILTER_LABELLED);
    if (c.unlabelled) request.set_label_filter(v1::ListObjectsRequest::LABEL_FILTER_UNLABELLED);
    absl::StatusOr<std::vector<v1::ObjectSummary>> listed = objects.ListObjects(request);
    if (!listed.ok()) return Fail(listed.status());
    found = std::move(*listed);
  }
  if (c.json) {
    v1::ListObjectsResponse all;
    for (const v1::ObjectSummary& o : found) *all.add_objects() = o;
    PrintJson(all);
  } else {
    PrintObjects(found);
  }
  return 0;
}

int ShowCommand(ObjectsClient& objects, const ObjectCommand& c) {
  uint64_t id = 0;
  if (!ParseId(c.words[2], id)) return BadUsage("object: ID must be a positive whole number");
  absl::StatusOr<v1::ObjectDetail> detail = objects.GetObject(c.words[1], id);
  if (!detail.ok()) return Fail(detail.status());
  if (c.json) {
    PrintJson(*detail);
    return 0;
  }
  const v1::ObjectSummary& s = detail->summary();
  std::cout << "object " << s.object_id() << " " << Name(s.label()) << ": " << s.sighting_count() << " sighting(s), "
            << s.model_count() << " observation(s) kept in " << detail->cluster_count() << " cluster(s), "
            << detail->view_count() << " views, model size " << detail->model_size() << "\n";
  if (s.object_id() != id) std::cout << "  (object " << id << " was merged into it)\n";
  if (detail->split_from()) std::cout << "  split from object " << detail->split_from() << "\n";
  PrintPlaces(detail->places());
  std::cout << "newest sightings:\n";
  for (const v1::Sighting& x : detail->sightings()) {
    std::cout << "  " << At(x.position()) << " " << Ago(x.seen_at()) << ", session " << x.session_id() << " track "
              << x.track_id() << ", score " << std::fixed << std::setprecision(2) << x.confidence()
              << (x.moved() ? ", moved" : "") << (x.has_standing() ? ", " + StandsOn(x.standing()) : "") << "\n";
  }
  return 0;
}

int LabelCommand(ObjectsClient& objects, const ObjectCommand& c) {
  uint64_t id = 0;
  if (!ParseId(c.words[2], id)) return BadUsage("label: ID must be a positive whole number");
  if (c.remove == (c.words.size() == 4)) return BadUsage("label: give either NAME or --remove");
  absl::StatusOr<v1::ObjectSummary> labelled = objects.LabelObject(c.words[1], id, c.remove ? "" : c.words[3]);
  if (!labelled.ok()) return Fail(labelled.status());
  if (c.json) {
    PrintJson(*labelled);
  } else if (labelled->label().empty()) {
    std::cout << "object " << labelled->object_id() << " has no name now\n";
  } else {
    std::cout << "object " << labelled->object_id() << " is now " << Name(labelled->label()) << "\n";
  }
  return 0;
}

int WhereIsCommand(ObjectsClient& objects, const ObjectCommand& c) {
  v1::WhereIsRequest request;
  request.set_site_id(c.words[1]);
  uint64_t id = 0;
  // A target that is a whole number is an object id; anything else a name.
  if (ParseId(c.words[2], id)) {
    request.set_object_id(id);
  } else {
    request.set_label(c.words[2]);
  }
  absl::StatusOr<v1::WhereIsResponse> answer = objects.WhereIs(request);
  if (!answer.ok()) return Fail(answer.status());
  if (c.json) {
    PrintJson(*answer);
    return 0;
  }
  std::cout << "object " << answer->object().object_id() << " " << Name(answer->object().label())
            << (answer->object().has_last_standing() ? ", last seen " + StandsOn(answer->object().last_standing()) : "")
            << ":\n";
  if (answer->places().empty()) std::cout << "  not seen anywhere yet\n";
  PrintPlaces(answer->places());
  if (!answer->candidates().empty()) std::cout << "  not found again since; it may be, most alike first:\n";
  for (const v1::WhereIsCandidate& candidate : answer->candidates()) {
    const v1::ObjectSummary& o = candidate.object();
    std::cout << "    object " << o.object_id() << " " << Name(o.label()) << " at " << At(o.last_position()) << ", "
              << Ago(o.last_seen()) << ", likeness " << std::fixed << std::setprecision(2) << candidate.likeness()
              << "\n";
  }
  return 0;
}

int LooksCommand(ObjectsClient& objects, const ObjectCommand& c) {
  v1::SuggestLooksRequest request;
  request.set_site_id(c.words[1]);
  request.set_max_results(c.max_results);
  if (c.from) {
    request.mutable_from()->set_x((*c.from)[0]);
    request.mutable_from()->set_y((*c.from)[1]);
  }
  absl::StatusOr<v1::SuggestLooksResponse> answer = objects.SuggestLooks(request);
  if (!answer.ok()) return Fail(answer.status());
  if (c.json) {
    PrintJson(*answer);
    return 0;
  }
  if (answer->looks().empty()) {
    std::cout << "nothing to look at again: no object within reach needs a look, or none can be reached\n";
  }
  double total = 0;
  for (const v1::LookSuggestion& look : answer->looks()) {
    const v1::ObjectSummary& o = look.object();
    total += look.approach_m() + look.look_m();
    std::cout << "object " << o.object_id() << " " << Name(o.label()) << " at " << At(o.last_position()) << ": "
              << look.why() << "\n"
              << std::fixed << std::setprecision(1) << "  drive " << look.approach_m() << " m, then round it "
              << look.look_m() << " m (" << look.route_size() << " poses; " << total << " m so far)\n";
  }
  return 0;
}

const char* KindName(v1::ObjectEvent::Kind kind);

// An event on one line: what happened to which object, and where it is.
std::string EventLine(const v1::ObjectEvent& e) {
  std::ostringstream line;
  line << KindName(e.kind()) << " object " << e.object().object_id() << " " << Name(e.object().label());
  if (e.object().has_position()) line << " at " << At(e.object().last_position());
  for (uint64_t r : e.related_object_ids()) line << (e.kind() == v1::ObjectEvent::KIND_SPLIT ? " from " : " <- ") << r;
  return line.str();
}

int RefineCommand(ObjectsClient& objects, const ObjectCommand& c) {
  absl::StatusOr<v1::RefineResponse> refined = objects.Refine(c.words[1]);
  if (!refined.ok()) return Fail(refined.status());
  if (c.json) {
    PrintJson(*refined);
    return 0;
  }
  std::cout << "refined " << c.words[1] << " over " << refined->observations() << " observations in "
            << std::fixed << std::setprecision(2) << refined->cpu_seconds() << " s: " << refined->objects_split()
            << " objects seen in two places at once split into " << refined->parts_split_off() << " more ("
            << refined->models_taken_apart() << " union models taken apart), " << refined->merges()
            << " moved things joined\n";
  for (const v1::ObjectEvent& e : refined->events()) std::cout << "  " << EventLine(e) << "\n";
  return 0;
}

int QuestionsCommand(ObjectsClient& objects, const ObjectCommand& c) {
  v1::ListQuestionsRequest request;
  request.set_site_id(c.words[1]);
  request.set_max_results(c.max_results);
  request.set_with_pictures(!c.pictures.empty());
  absl::StatusOr<v1::ListQuestionsResponse> asked = objects.ListQuestions(request);
  if (!asked.ok()) return Fail(asked.status());
  if (c.json) {
    PrintJson(*asked);
    return 0;
  }
  if (asked->questions().empty()) std::cout << "no questions: nothing the answer to one would settle\n";
  for (const v1::Question& q : asked->questions()) {
    std::cout << q.question_id() << ": " << q.why() << "\n  answer: semap answer " << c.words[1] << " "
              << q.question_id() << (q.kind() == v1::Question::KIND_SAME_THING ? " same|different\n" : " NAME\n");
    if (c.pictures.empty()) continue;
    std::string file = q.question_id();
    std::replace(file.begin(), file.end(), ':', '-');
    const std::string path = c.pictures + "/" + file + ".png";
    if (q.picture_png().empty()) {
      std::cout << "  no picture: the map holds nothing round it\n";
      continue;
    }
    std::ofstream file_out(path, std::ios::binary);
    if (!(file_out << q.picture_png())) {
      std::cerr << "semap: cannot write " << path << "\n";
      return 1;
    }
    std::cout << "  picture: " << path << "\n";
  }
  return 0;
}

// "2026-12-20 23:00 UTC": the start of an hour of the server's clock.
std::string HourText(double unix_s) {
  return absl::FormatTime("%Y-%m-%d %H:%M UTC", absl::FromUnixSeconds(static_cast<int64_t>(unix_s)),
                          absl::UTCTimeZone());
}

int PeopleCommand(ObjectsClient& objects, const ObjectCommand& c) {
  v1::PeopleSeenRequest request;
  request.set_site_id(c.words[1]);
  request.set_since(c.since);
  absl::StatusOr<v1::PeopleSeenResponse> seen = objects.PeopleSeen(request);
  if (!seen.ok()) return Fail(seen.status());
  if (c.json) {
    PrintJson(*seen);
    return 0;
  }
  uint64_t sightings = 0;
  for (const v1::PeopleSeenCount& n : seen->counts()) sightings += n.sightings();
  std::cout << sightings << " sighting(s) of people and other things that move on their own"
            << (c.since > 0 ? " since then" : " in the last day") << (seen->truncated() ? " (more not shown)" : "")
            << "\n";
  for (const v1::PeopleSeenCount& n : seen->counts()) {
    std::cout << "  " << HourText(n.hour_start()) << "  x " << std::fixed << std::setprecision(1)
              << n.square_min().x() << " to " << n.square_min().x() + n.square_m() << ", y " << n.square_min().y()
              << " to " << n.square_min().y() + n.square_m() << ": " << n.sightings() << "\n";
  }
  return 0;
}

int AnswerCommand(ObjectsClient& objects, const ObjectCommand& c) {
  absl::StatusOr<v1::AnswerQuestionResponse> answered = objects.AnswerQuestion(c.words[1], c.words[2], c.words[3]);
  if (!answered.ok()) return Fail(answered.status());
  if (c.json) {
    PrintJson(*answered);
    return 0;
  }
  std::cout << "answered " << c.words[2] << ": " << c.words[3] << "\n";
  for (const v1::ObjectEvent& e : answered->events()) std::cout << "  " << EventLine(e) << "\n";
  return 0;
}

const char* KindName(v1::ObjectEvent::Kind kind) {
  switch (kind) {
    case v1::ObjectEvent::KIND_NEW: return "NEW";
    case v1::ObjectEvent::KIND_MOVED: return "MOVED";
    case v1::ObjectEvent::KIND_LABELLED: return "LABELLED";
    case v1::ObjectEvent::KIND_MERGED: return "MERGED";
    case v1::ObjectEvent::KIND_SPLIT: return "SPLIT";
    case v1::ObjectEvent::KIND_FORGOTTEN: return "FORGOTTEN";
    default: return "?";
  }
}

int WatchCommand(ObjectsClient& objects, const ObjectCommand& c) {
  if (!c.json) std::cerr << "watching " << c.words[1] << "'s objects; Ctrl-C stops\n";
  absl::Status ended = objects.WatchEvents(c.words[1], [&](const v1::ObjectEvent& e) {
    if (c.json) {
      PrintJson(e);
    } else {
      std::cout << EventLine(e) << std::endl;
    }
    return true;
  });
  return ended.ok() ? 0 : Fail(ended);
}

}  // namespace

int Fail(const absl::Status& status) {
  std::cerr << "semap: " << absl::StatusCodeToString(status.code()) << ": " << status.message() << "\n";
  return 1;
}

void PrintJson(const google::protobuf::Message& message) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  std::cout << json;
}

bool IsObjectCommand(const std::string& verb) {
  return verb == "objects" || verb == "object" || verb == "label" || verb == "where-is" || verb == "watch" ||
         verb == "looks" || verb == "refine" || verb == "questions" || verb == "answer" || verb == "people";
}

int RunObjectCommand(ObjectsClient& objects, const ObjectCommand& c) {
  const std::string& verb = c.words[0];
  const std::size_t n = c.words.size();
  if (c.labelled && c.unlabelled) return BadUsage("--labelled and --unlabelled exclude each other");
  if (verb == "objects" && n == 2) return ListCommand(objects, c);
  if (verb == "object" && n == 3) return ShowCommand(objects, c);
  if (verb == "label" && (n == 3 || n == 4)) return LabelCommand(objects, c);
  if (verb == "where-is" && n == 3) return WhereIsCommand(objects, c);
  if (verb == "watch" && n == 2) return WatchCommand(objects, c);
  if (verb == "looks" && n == 2) return LooksCommand(objects, c);
  if (verb == "refine" && n == 2) return RefineCommand(objects, c);
  if (verb == "questions" && n == 2) return QuestionsCommand(objects, c);
  if (verb == "answer" && n == 4) return AnswerCommand(objects, c);
  if (verb == "people" && n == 2) return PeopleCommand(objects, c);
  return BadUsage(absl::StrCat(verb, ": wrong arguments"));
}

}  // namespace semap::client
