#ifndef SEMAP_SERVER_OBJECTS_SERVICE_H_
#define SEMAP_SERVER_OBJECTS_SERVICE_H_

#include <atomic>

#include "core/memory/look_suggestions.h"
#include "semap/v1/objects.grpc.pb.h"
#include "server/access_policy.h"
#include "server/site_registry.h"
#include "server/watch_call.h"

namespace semap::server {

// Objects: the object memory of each site, through the site registry. Arguments are
// checked first (INVALID_ARGUMENT naming the field and rule); unknown sites and objects
// are NOT_FOUND.
//
// WatchEvents is on gRPC's callback API (a watcher holds no thread, watch_call.h); the
// other calls are short and synchronous.
class ObjectsService final : public v1::Objects::WithCallbackMethod_WatchEvents<v1::Objects::Service> {
 public:
  ObjectsService(const WatchShared& watch, const CallAuthoriser& auth, const LookOptions& looks = {})
      : registry_(watch.registry), watch_(watch), auth_(auth), look_options_(looks) {}

  grpc::Status ListObjects(grpc::ServerContext*, const v1::ListObjectsRequest* request,
                           v1::ListObjectsResponse* response) override;
  grpc::Status GetObject(grpc::ServerContext*, const v1::GetObjectRequest* request,
                         v1::ObjectDetail* response) override;
  grpc::Status WhereIs(grpc::ServerContext*, const v1::WhereIsRequest* request,
                       v1::WhereIsResponse* response) override;
  grpc::Status ObjectsNear(grpc::ServerContext*, const v1::ObjectsNearRequest* request,
                           v1::ListObjectsResponse* response) override;
  grpc::Status LabelObject(grpc::ServerContext*, const v1::LabelObjectRequest* request,
                           v1::ObjectSummary* response) override;
  grpc::Status ListQuestions(grpc::ServerContext* context, const v1::ListQuestionsRequest* request,
                             v1::ListQuestionsResponse* response) override;
  grpc::Status AnswerQuestion(grpc::ServerContext* context, const v1::AnswerQuestionRequest* request,
                              v1::AnswerQuestionResponse* response) override;
  grpc::Status Refine(grpc::ServerContext* context, const v1::RefineRequest* request,
                      v1::RefineResponse* response) override;
  grpc::Status PeopleSeen(grpc::ServerContext* context, const v1::PeopleSeenRequest* request,
                          v1::PeopleSeenResponse* response) override;
  grpc::Status SuggestLooks(grpc::ServerContext*, const v1::SuggestLooksRequest* request,
                            v1::SuggestLooksResponse* response) override;
  grpc::ServerWriteReactor<v1::ObjectEvent>* WatchEvents(grpc::CallbackServerContext* context,
                                                        const v1::WatchEventsRequest* request) override;

 private:
  SiteRegistry& registry_;
  const WatchShared watch_;
  const CallAuthoriser& auth_;
  const LookOptions look_options_;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_OBJECTS_SERVICE_H_
