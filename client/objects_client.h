#ifndef SEMAP_CLIENT_OBJECTS_CLIENT_H_
#define SEMAP_CLIENT_OBJECTS_CLIENT_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/channel.h>

#include "absl/status/statusor.h"
#include "semap/v1/objects.grpc.pb.h"

namespace semap::client {

// The Objects service, synchronously. Calls fail with the server's status, or UNAVAILABLE
// naming the address when it cannot be reached.
class ObjectsClient {
 public:
  ObjectsClient(std::shared_ptr<grpc::Channel> channel, std::string address);

  // Every object passing the request's filters, page after page.
  absl::StatusOr<std::vector<v1::ObjectSummary>> ListObjects(v1::ListObjectsRequest request);
  absl::StatusOr<v1::ObjectDetail> GetObject(const std::string& site_id, uint64_t object_id,
                                             uint32_t max_sightings = 0);
  absl::StatusOr<v1::WhereIsResponse> WhereIs(const v1::WhereIsRequest& request);
  absl::StatusOr<v1::ListObjectsResponse> ObjectsNear(const v1::ObjectsNearRequest& request);
  absl::StatusOr<v1::ObjectSummary> LabelObject(const std::string& site_id, uint64_t object_id,
                                                const std::string& label);
  absl::StatusOr<v1::SuggestLooksResponse> SuggestLooks(const v1::SuggestLooksRequest& request);
  absl::StatusOr<v1::RefineResponse> Refine(const std::string& site_id);
  absl::StatusOr<v1::ListQuestionsResponse> ListQuestions(const v1::ListQuestionsRequest& request);
  absl::StatusOr<v1::PeopleSeenResponse> PeopleSeen(const v1::PeopleSeenRequest& request);
  absl::StatusOr<v1::AnswerQuestionResponse> AnswerQuestion(const std::string& site_id, const std::string& question_id,
                                                            const std::string& answer);
  // Streams the site's object events to `on_event` until it returns false, the server
  // ends the call, or `context` is cancelled; returns how the call ended (OK when
  // on_event stopped it).
  absl::Status WatchEvents(const std::string& site_id, const std::function<bool(const v1::ObjectEvent&)>& on_event,
                           grpc::ClientContext* context = nullptr);

 private:
  std::string address_;
  std::unique_ptr<v1::Objects::Stub> stub_;
};

}  // namespace semap::client

#endif  // SEMAP_CLIENT_OBJECTS_CLIENT_H_
