#include "server/objects_service.h"

#include <cmath>
#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/memory/object_queries.h"
#include "core/sensors/frame_validation.h"
#include "server/conversions.h"
#include "server/object_conversions.h"
#include "server/question_conversions.h"

namespace semap::server {
namespace {

constexpr uint32_t kDefaultPageSize = 100, kMaxPageSize = 1000;
constexpr uint32_t kDefaultSightings = 20;
constexpr uint32_t kDefaultPlaces = 5, kMaxPlaces = 50;
constexpr double kMaxRadiusM = 1000.0;
// Each look planned is a search of the robot's surroundings under the site's lock: a call
// plans at most LookOptions::attempts_per_look times this many.
constexpr uint32_t kDefaultLooks = 5, kMaxLooks = 20;
// A person answers a few questions at a time; each may carry a picture of up to 60 m.
constexpr uint32_t kDefaultQuestions = 3, kMaxQuestions = 20;
// "same:ID:ID" with two 20-digit ids; an answer is a name at most (ObjectMemory's 128
// characters of UTF-8, 4 bytes each at most).
constexpr std::size_t kMaxQuestionIdBytes = 64, kMaxAnswerBytes = 512;
// People counts are rows of an hour and a square: a month of a floor's squares fits.
constexpr uint32_t kDefaultPeopleCounts = 200, kMaxPeopleCounts = 2000;
constexpr double kDefaultPeopleInterval_s = 24 * 3600.0;

// A count argument: 0 means the default, above the maximum is refused.
absl::StatusOr<uint32_t> CountArgument(const char* field, uint32_t value, uint32_t fallback, uint32_t most) {
  if (value > most) return absl::InvalidArgumentError(absl::StrCat(field, " is ", value, "; at most ", most));
  return value == 0 ? fallback : value;
}

absl::Status CheckPoint(const char* field, const v1::Point2D& p) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
    return absl::InvalidArgumentError(absl::StrCat(field, " must be finite"));
  }
  return absl::OkStatus();
}

absl::StatusOr<ObjectFilter> FilterOf(const v1::ListObjectsRequest& request) {
  ObjectFilter filter;
  switch (request.label_filter()) {
    case v1::ListObjectsRequest::LABEL_FILTER_LABELLED: filter.labels = ObjectFilter::Labels::kLabelled; break;
    case v1::ListObjectsRequest::LABEL_FILTER_UNLABELLED: filter.labels = ObjectFilter::Labels::kUnlabelled; break;
    case v1::ListObjectsRequest::LABEL_FILTER_ANY: break;
    default: return absl::InvalidArgumentError(absl::StrCat("label_filter ", request.label_filter(), " is unknown"));
  }
  if (!std::isfinite(request.seen_since()) || request.seen_since() < 0) {
    return absl::InvalidArgumentError("seen_since must be a finite Unix time, or 0 for any time");
  }
  filter.seen_since = request.seen_since();
  filter.include_moving = request.include_moving();
  if (request.has_region()) {
    const v1::Region& r = request.region();
    if (absl::Status s = CheckPoint("region.min", r.min()); !s.ok()) return s;
    if (absl::Status s = CheckPoint("region.max", r.max()); !s.ok()) return s;
    if (r.min().x() > r.max().x() || r.min().y() > r.max().y()) {
      return absl::InvalidArgumentError("region.min must not exceed region.max on either axis");
    }
    filter.region = {{r.min().x(), r.min().y()}, {r.max().x(), r.max().y()}};
  }
  return filter;
}

absl::StatusOr<ObjectId> PageStart(const std::string& token) {
  if (token.empty()) return ObjectId{0};
  ObjectId after = 0;
  if (!absl::SimpleAtoi(token, &after)) {
    return absl::InvalidArgumentError(absl::StrCat("page_token '", token, "' is not one this server gave"));
  }
  return after;
}

absl::Status UnknownObject(const std::string& site_id, ObjectId id) {
  return absl::NotFoundError(absl::StrCat("object ", id, " does not exist in site '", site_id, "'"));
}

}  // namespace

grpc::Status ObjectsService::ListObjects(grpc::ServerContext* context, const v1::ListObjectsRequest* request,
                                         v1::ListObjectsResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  absl::StatusOr<ObjectFilter> filter = FilterOf(*request);
  if (!filter.ok()) return ToGrpcStatus(filter.status());
  absl::StatusOr<uint32_t> size = CountArgument("page_size", request->page_size(), kDefaultPageSize, kMaxPageSize);
  if (!size.ok()) return ToGrpcStatus(size.status());
  absl::StatusOr<ObjectId> after = PageStart(request->page_token());
  if (!after.ok()) return ToGrpcStatus(after.status());
  return ToGrpcStatus(registry_.ReadSite(request->site_id(), [&](const auto&, const SitePipeline& site) {
    const ObjectPage page = semap::ListObjects(site.objects(), *filter, *after, *size);
    for (const LearnedObject* o : page.objects) *response->add_objects() = ToSummary(*o);
    if (page.next_after) response->set_next_page_token(absl::StrCat(page.next_after));
    return absl::OkStatus();
  }));
}

grpc::Status ObjectsService::GetObject(grpc::ServerContext* context, const v1::GetObjectRequest* request,
                                       v1::ObjectDetail* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  if (request->object_id() == 0) return ToGrpcStatus(absl::InvalidArgumentError("object_id must be set"));
  return ToGrpcStatus(registry_.ReadSite(request->site_id(), [&](const auto&, const SitePipeline& site) {
    // As many as the memory keeps of each object.
    const auto kept = static_cast<uint32_t>(site.objects().options().recent_sightings);
    absl::StatusOr<uint32_t> sightings =
        CountArgument("max_sightings", request->max_sightings(), std::min(kDefaultSightings, kept), kept);
    if (!sightings.ok()) return sightings.status();
    const LearnedObject* object = site.objects().Find(request->object_id());
    if (object == nullptr) return UnknownObject(request->site_id(), request->object_id());
    *response = ToDetail(*object, site.objects(), site.learner_memory(), *sightings, UnixNow());
    return absl::OkStatus();
  }));
}

grpc::Status ObjectsService::WhereIs(grpc::ServerContext* context, const v1::WhereIsRequest* request,
                                     v1::WhereIsResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  if (request->target_case() == v1::WhereIsRequest::TARGET_NOT_SET) {
    return ToGrpcStatus(absl::InvalidArgumentError("say what to find: label or object_id"));
  }
  absl::StatusOr<uint32_t> limit = CountArgument("max_results", request->max_results(), kDefaultPlaces, kMaxPlaces);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  return ToGrpcStatus(registry_.ReadSite(request->site_id(), [&](const auto&, const SitePipeline& site) {
    const ObjectMemory& objects = site.objects();
    const LearnedObject* object = nullptr;
    if (request->target_case() == v1::WhereIsRequest::kLabel) {
      absl::StatusOr<std::string> name = objects.CheckLabel(request->label());
      if (!name.ok()) return name.status();
      if (name->empty()) return absl::InvalidArgumentError("label is empty; give a name or an object_id");
      object = objects.FindByLabel(*name);
      if (object == nullptr) {
        return absl::NotFoundError(absl::StrCat("no object is named '", *name, "' in site '", request->site_id(), "'"));
      }
    } else {
      if (request->object_id() == 0) return absl::InvalidArgumentError("object_id must not be 0");
      object = objects.Find(request->object_id());
      if (object == nullptr) return UnknownObject(request->site_id(), request->object_id());
    }
    *response->mutable_object() = ToSummary(*object);
    for (const RankedPlace& p :
         RankPlaces(*object, UnixNow(), *limit, objects.options().places, objects.Missing(object->id))) {
      *response->add_places() = ToProto(p, object->id);
    }
    for (const ObjectMemory::GoneCandidate& c : objects.WhereGoneMayBe(object->id, *limit)) {
      v1::WhereIsCandidate* candidate = response->add_candidates();
      *candidate->mutable_object() = ToSummary(*objects.Find(c.object));
      candidate->set_likeness(c.likeness);
      candidate->set_reason("first seen after this object was last seen in its place, which has since been seen empty");
    }
    return absl::OkStatus();
  }));
}

grpc::Status ObjectsService::ObjectsNear(grpc::ServerContext* context, const v1::ObjectsNearRequest* request,
                                         v1::ListObjectsResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  if (absl::Status s = CheckPoint("point", request->point()); !s.ok()) return ToGrpcStatus(s);
  if (!(request->radius() > 0 && request->radius() <= kMaxRadiusM)) {
    return ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrCat("radius is ", request->radius(), "; it must be over 0 and at most ", kMaxRadiusM, " m")));
  }
  absl::StatusOr<uint32_t> limit = CountArgument("max_results", request->max_results(), kDefaultPageSize, kMaxPageSize);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  const Eigen::Vector2d point(request->point().x(), request->point().y());
  return ToGrpcStatus(registry_.ReadSite(request->site_id(), [&](const auto&, const SitePipeline& site) {
    for (const LearnedObject* o :
         semap::ObjectsNear(site.objects(), point, request->radius(), *limit, request->include_moving())) {
      *response->add_objects() = ToSummary(*o);
    }
    return absl::OkStatus();
  }));
}

grpc::Status ObjectsService::LabelObject(grpc::ServerContext* context, const v1::LabelObjectRequest* request,
                                         v1::ObjectSummary* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kName); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  if (request->object_id() == 0) return ToGrpcStatus(absl::InvalidArgumentError("object_id must be set"));
  absl::StatusOr<LearnedObject> object = registry_.LabelObject(request->site_id(), request->object_id(), request->label());
  if (!object.ok()) return ToGrpcStatus(object.status());
  *response = ToSummary(*object);
  return grpc::Status::OK;
}

grpc::Status ObjectsService::ListQuestions(grpc::ServerContext* context, const v1::ListQuestionsRequest* request,
                                           v1::ListQuestionsResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  absl::StatusOr<uint32_t> limit =
      CountArgument("max_results", request->max_results(), kDefaultQuestions, kMaxQuestions);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  return ToGrpcStatus(registry_.ReadSite(request->site_id(), [&](const auto&, const SitePipeline& site) {
    for (const Question& q : semap::ListQuestions(site.learning(), *limit, QuestionOptions{})) {
      *response->add_questions() = ToProto(q, site.objects(), site.grid(), request->with_pictures());
    }
    return absl::OkStatus();
  }));
}

grpc::Status ObjectsService::AnswerQuestion(grpc::ServerContext* context, const v1::AnswerQuestionRequest* request,
                                            v1::AnswerQuestionResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kName); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  // Both are echoed in statuses: bounded first.
  if (request->question_id().size() > kMaxQuestionIdBytes || request->answer().size() > kMaxAnswerBytes) {
    return ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat("question_id may hold ", kMaxQuestionIdBytes,
                                                                " bytes and answer ", kMaxAnswerBytes)));
  }
  absl::StatusOr<std::vector<v1::ObjectEvent>> events =
      registry_.AnswerQuestion(request->site_id(), request->question_id(), request->answer());
  if (!events.ok()) return ToGrpcStatus(events.status());
  for (v1::ObjectEvent& e : *events) *response->add_events() = std::move(e);
  return grpc::Status::OK;
}

grpc::Status ObjectsService::PeopleSeen(grpc::ServerContext* context, const v1::PeopleSeenRequest* request,
                                        v1::PeopleSeenResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  absl::StatusOr<uint32_t> limit =
      CountArgument("max_results", request->max_results(), kDefaultPeopleCounts, kMaxPeopleCounts);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  const double until = request->until() != 0 ? request->until() : UnixNow();
  const double since = request->since() != 0 ? request->since() : until - kDefaultPeopleInterval_s;
  if (!std::isfinite(since) || !std::isfinite(until) || since < 0 || since >= until) {
    return ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrCat("since (", since, ") and until (", until, ") must be Unix seconds, since before until")));
  }
  return ToGrpcStatus(registry_.ReadSite(request->site_id(), [&](const auto&, const SitePipeline& site) {
    const PeopleCounts& people = site.objects().people();
    const PeopleCountOptions& o = people.options();
    std::vector<PeopleCount> counts = people.Between(since, until, *limit + 1);
    response->set_truncated(counts.size() > *limit);
    if (counts.size() > *limit) counts.pop_back();
    for (const PeopleCount& c : counts) {
      v1::PeopleSeenCount* out = response->add_counts();
      out->set_hour_start(static_cast<double>(c.hour) * o.hour_s);
      out->mutable_square_min()->set_x(c.cell_x * o.cell_m);
      out->mutable_square_min()->set_y(c.cell_y * o.cell_m);
      out->set_square_m(o.cell_m);
      out->set_sightings(static_cast<uint64_t>(c.sightings));
    }
    return absl::OkStatus();
  }));
}

grpc::Status ObjectsService::Refine(grpc::ServerContext* context, const v1::RefineRequest* request,
                                    v1::RefineResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kName); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  absl::StatusOr<SiteRegistry::Refined> refined = registry_.Refine(request->site_id());
  if (!refined.ok()) return ToGrpcStatus(refined.status());
  const RefineResult& r = refined->result;
  response->set_observations(static_cast<uint32_t>(r.observations));
  response->set_objects_split(static_cast<uint32_t>(r.objects_split));
  response->set_parts_split_off(static_cast<uint32_t>(r.parts_split_off));
  response->set_models_taken_apart(static_cast<uint32_t>(r.models_taken_apart));
  response->set_merges(static_cast<uint32_t>(r.merges));
  for (v1::ObjectEvent& e : refined->events) *response->add_events() = std::move(e);
  for (const RefineResult::Moved& m : r.moved) {
    v1::MovedObservation* moved = response->add_moved();
    moved->set_session_id(m.session_id);
    moved->set_track_id(m.track_id);
    moved->set_object_id(m.to);
  }
  response->set_cpu_seconds(refined->cpu_seconds);
  return grpc::Status::OK;
}

grpc::Status ObjectsService::SuggestLooks(grpc::ServerContext* context, const v1::SuggestLooksRequest* request,
                                          v1::SuggestLooksResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return ToGrpcStatus(s);
  absl::StatusOr<uint32_t> limit = CountArgument("max_results", request->max_results(), kDefaultLooks, kMaxLooks);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  Pose2 from;
  if (request->has_from()) {
    const v1::Pose2D& p = request->from();
    const double most = FrameLimits{}.max_abs_coordinate_m;
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.theta()) || std::abs(p.x()) > most ||
        std::abs(p.y()) > most) {
      return ToGrpcStatus(absl::InvalidArgumentError(
          absl::StrCat("from must be finite and within ", most, " m of the map frame's origin")));
    }
    from = {p.x(), p.y(), p.theta()};
  }
  return ToGrpcStatus(registry_.ReadSite(request->site_id(), [&](const auto&, const SitePipeline& site) {
    absl::StatusOr<std::vector<LookSuggestion>> looks =
        semap::SuggestLooks(site.objects(), site.grid(), from, *limit, look_options_);
    if (!looks.ok()) return looks.status();
    for (const LookSuggestion& look : *looks) *response->add_looks() = ToProto(look, site.objects(), site.learner_memory());
    return absl::OkStatus();
  }));
}

namespace {

// A watch refused before it started.
class RefusedWatch final : public grpc::ServerWriteReactor<v1::ObjectEvent> {
 public:
  explicit RefusedWatch(const grpc::Status& why) { Finish(why); }
  void OnDone() override { delete this; }
};

}  // namespace

grpc::ServerWriteReactor<v1::ObjectEvent>* ObjectsService::WatchEvents(grpc::CallbackServerContext* context,
                                                                       const v1::WatchEventsRequest* request) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return new RefusedWatch(denied);
  if (absl::Status s = ValidateSiteId(request->site_id()); !s.ok()) return new RefusedWatch(ToGrpcStatus(s));
  return StartWatch(watch_, context, request->site_id());
}

}  // namespace semap::server
