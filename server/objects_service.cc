#include "server/objects_service.h"

#include <string>

namespace semap::server {
namespace {

grpc::Status NotBuilt(const std::string& method) {
  return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                      "Objects." + method +
                          " is not available yet: this server does not learn objects (tracking, "
                          "view descriptors and graph clustering are still to be built)");
}

}  // namespace

grpc::Status ObjectsService::ListObjects(grpc::ServerContext*, const v1::ListObjectsRequest*,
                                         v1::ListObjectsResponse*) {
  return NotBuilt("ListObjects");
}
grpc::Status ObjectsService::GetObject(grpc::ServerContext*, const v1::GetObjectRequest*,
                                       v1::ObjectDetail*) {
  return NotBuilt("GetObject");
}
grpc::Status ObjectsService::WhereIs(grpc::ServerContext*, const v1::WhereIsRequest*,
                                     v1::WhereIsResponse*) {
  return NotBuilt("WhereIs");
}
grpc::Status ObjectsService::ObjectsNear(grpc::ServerContext*, const v1::ObjectsNearRequest*,
                                         v1::ListObjectsResponse*) {
  return NotBuilt("ObjectsNear");
}
grpc::Status ObjectsService::LabelObject(grpc::ServerContext*, const v1::LabelObjectRequest*,
                                         v1::ObjectSummary*) {
  return NotBuilt("LabelObject");
}
grpc::Status ObjectsService::WatchEvents(grpc::ServerContext*, const v1::WatchEventsRequest*,
                                         grpc::ServerWriter<v1::ObjectEvent>*) {
  return NotBuilt("WatchEvents");
}

}  // namespace semap::server
