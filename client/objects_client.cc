#include "client/objects_client.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "client/call_status.h"
#include "client/site_routing.h"

namespace semap::client {
namespace {

// One unary call with the client's deadline.
template <typename Request, typename Response, typename Method>
absl::StatusOr<Response> Call(v1::Objects::Stub& stub, Method method, const Request& request,
                              const std::string& address) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kCallTimeout);
  RouteToSite(context, request.site_id());
  Response response;
  const grpc::Status status = (stub.*method)(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, address);
  return response;
}

}  // namespace

ObjectsClient::ObjectsClient(std::shared_ptr<grpc::Channel> channel, std::string address)
    : address_(std::move(address)), stub_(v1::Objects::NewStub(channel)) {}

absl::StatusOr<std::vector<v1::ObjectSummary>> ObjectsClient::ListObjects(v1::ListObjectsRequest request) {
  std::vector<v1::ObjectSummary> objects;
  do {
    absl::StatusOr<v1::ListObjectsResponse> page = Call<v1::ListObjectsRequest, v1::ListObjectsResponse>(
        *stub_, &v1::Objects::Stub::ListObjects, request, address_);
    if (!page.ok()) return page.status();
    objects.insert(objects.end(), page->objects().begin(), page->objects().end());
    request.set_page_token(page->next_page_token());
  } while (!request.page_token().empty());
  return objects;
}

absl::StatusOr<v1::ObjectDetail> ObjectsClient::GetObject(const std::string& site_id, uint64_t object_id,
                                                          uint32_t max_sightings) {
  v1::GetObjectRequest request;
  request.set_site_id(site_id);
  request.set_object_id(object_id);
  request.set_max_sightings(max_sightings);
  return Call<v1::GetObjectRequest, v1::ObjectDetail>(*stub_, &v1::Objects::Stub::GetObject, request, address_);
}

absl::StatusOr<v1::WhereIsResponse> ObjectsClient::WhereIs(const v1::WhereIsRequest& request) {
  return Call<v1::WhereIsRequest, v1::WhereIsResponse>(*stub_, &v1::Objects::Stub::WhereIs, request, address_);
}

absl::StatusOr<v1::SuggestLooksResponse> ObjectsClient::SuggestLooks(const v1::SuggestLooksRequest& request) {
  return Call<v1::SuggestLooksRequest, v1::SuggestLooksResponse>(*stub_, &v1::Objects::Stub::SuggestLooks, request,
                                                                 address_);
}

absl::StatusOr<v1::RefineResponse> ObjectsClient::Refine(const std::string& site_id) {
  v1::RefineRequest request;
  request.set_site_id(site_id);
  return Call<v1::RefineRequest, v1::RefineResponse>(*stub_, &v1::Objects::Stub::Refine, request, address_);
}

absl::StatusOr<v1::ListQuestionsResponse> ObjectsClient::ListQuestions(const v1::ListQuestionsRequest& request) {
  return Call<v1::ListQuestionsRequest, v1::ListQuestionsResponse>(*stub_, &v1::Objects::Stub::ListQuestions, request,
                                                                   address_);
}

absl::StatusOr<v1::PeopleSeenResponse> ObjectsClient::PeopleSeen(const v1::PeopleSeenRequest& request) {
  return Call<v1::PeopleSeenRequest, v1::PeopleSeenResponse>(*stub_, &v1::Objects::Stub::PeopleSeen, request,
                                                             address_);
}

absl::StatusOr<v1::AnswerQuestionResponse> ObjectsClient::AnswerQuestion(const std::string& site_id,
                                                                         const std::string& question_id,
                                                                         const std::string& answer) {
  v1::AnswerQuestionRequest request;
  request.set_site_id(site_id);
  request.set_question_id(question_id);
  request.set_answer(answer);
  return Call<v1::AnswerQuestionRequest, v1::AnswerQuestionResponse>(*stub_, &v1::Objects::Stub::AnswerQuestion,
                                                                     request, address_);
}

absl::StatusOr<v1::ListObjectsResponse> ObjectsClient::ObjectsNear(const v1::ObjectsNearRequest& request) {
  return Call<v1::ObjectsNearRequest, v1::ListObjectsResponse>(*stub_, &v1::Objects::Stub::ObjectsNear, request,
                                                               address_);
}

absl::StatusOr<v1::ObjectSummary> ObjectsClient::LabelObject(const std::string& site_id, uint64_t object_id,
                                                             const std::string& label) {
  v1::LabelObjectRequest request;
  request.set_site_id(site_id);
  request.set_object_id(object_id);
  request.set_label(label);
  return Call<v1::LabelObjectRequest, v1::ObjectSummary>(*stub_, &v1::Objects::Stub::LabelObject, request, address_);
}

absl::Status ObjectsClient::WatchEvents(const std::string& site_id,
                                        const std::function<bool(const v1::ObjectEvent&)>& on_event,
                                        grpc::ClientContext* context) {
  grpc::ClientContext own;
  grpc::ClientContext* used = context ? context : &own;
  RouteToSite(*used, site_id);
  v1::WatchEventsRequest request;
  request.set_site_id(site_id);
  std::unique_ptr<grpc::ClientReader<v1::ObjectEvent>> reader = stub_->WatchEvents(used, request);
  v1::ObjectEvent event;
  while (reader->Read(&event)) {
    if (!on_event(event)) {
      used->TryCancel();
      reader->Finish().IgnoreError();
      return absl::OkStatus();
    }
  }
  return FromGrpc(reader->Finish(), address_);
}

}  // namespace semap::client
