#ifndef SEMAP_SERVER_MAPS_SERVICE_H_
#define SEMAP_SERVER_MAPS_SERVICE_H_

#include "semap/v1/maps.grpc.pb.h"
#include "server/access_policy.h"
#include "server/site_registry.h"

namespace semap::server {

// Maps: thin handlers over the site registry.
class MapsService final : public v1::Maps::Service {
 public:
  struct Options {
    // The most cells (pixels, for a drawn PNG) one GetStaticMap answer holds; a larger
    // map is read by regions. 4096 x 4096: 200 x 200 m at 5 cm, 16 MB raw.
    uint64_t max_response_cells = 4096ull * 4096ull;
    // Sessions a MapInfo lists, newest first: a site fed for years has thousands.
    std::size_t sessions_listed = 100;
    std::size_t sessions_listed_by_list_maps = 10;
  };
  MapsService(SiteRegistry& registry, const Options& options, const CallAuthoriser& auth)
      : registry_(registry), options_(options), auth_(auth) {}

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
  // The site's metadata, with its newest `sessions` sessions, or only `session_id`'s.
  absl::Status DescribeSite(const std::string& site_id, std::size_t sessions, const std::string& session_id,
                            v1::MapInfo* info);
  // The mapped cells a request asks for (all, or those in its region), within the
  // response limit.
  absl::StatusOr<CellBounds> RequestedCells(const v1::GetStaticMapRequest& request, const OccupancyGrid& grid) const;

  SiteRegistry& registry_;
  const Options options_;
  const CallAuthoriser& auth_;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_MAPS_SERVICE_H_
