#ifndef SEMAP_SERVER_OBJECTS_SERVICE_H_
#define SEMAP_SERVER_OBJECTS_SERVICE_H_

#include "semap/v1/objects.grpc.pb.h"

namespace semap::server {

// Objects: the object memory is not built yet (it needs tracking, view descriptors and
// graph clustering). Every method says so with UNIMPLEMENTED rather than answer with
// nothing that could be mistaken for "no objects".
class ObjectsService final : public v1::Objects::Service {
 public:
  grpc::Status ListObjects(grpc::ServerContext*, const v1::ListObjectsRequest*,
                           v1::ListObjectsResponse*) override;
  grpc::Status GetObject(grpc::ServerContext*, const v1::GetObjectRequest*, v1::ObjectDetail*) override;
  grpc::Status WhereIs(grpc::ServerContext*, const v1::WhereIsRequest*, v1::WhereIsResponse*) override;
  grpc::Status ObjectsNear(grpc::ServerContext*, const v1::ObjectsNearRequest*,
                           v1::ListObjectsResponse*) override;
  grpc::Status LabelObject(grpc::ServerContext*, const v1::LabelObjectRequest*,
                           v1::ObjectSummary*) override;
  grpc::Status WatchEvents(grpc::ServerContext*, const v1::WatchEventsRequest*,
                           grpc::ServerWriter<v1::ObjectEvent>*) override;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_OBJECTS_SERVICE_H_
