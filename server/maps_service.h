#ifndef SEMAP_SERVER_MAPS_SERVICE_H_
#define SEMAP_SERVER_MAPS_SERVICE_H_

#include "semap/v1/maps.grpc.pb.h"
#include "server/site_registry.h"

namespace semap::server {

// Maps: thin handlers over the site registry.
class MapsService final : public v1::Maps::Service {
 public:
  explicit MapsService(SiteRegistry& registry) : registry_(registry) {}

  grpc::Status CreateMap(grpc::ServerContext*, const v1::CreateMapRequest* request,
                         v1::MapInfo* response) override;
  grpc::Status ListMaps(grpc::ServerContext*, const v1::ListMapsRequest* request,
                        v1::ListMapsResponse* response) override;
  grpc::Status GetMap(grpc::ServerContext*, const v1::GetMapRequest* request,
                      v1::MapInfo* response) override;
  grpc::Status GetStaticMap(grpc::ServerContext*, const v1::GetStaticMapRequest* request,
                            v1::StaticMap* response) override;
  grpc::Status DeleteMap(grpc::ServerContext*, const v1::DeleteMapRequest* request,
                         v1::DeleteMapResponse* response) override;

 private:
  absl::Status DescribeSite(const std::string& site_id, v1::MapInfo* info);

  SiteRegistry& registry_;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_MAPS_SERVICE_H_
