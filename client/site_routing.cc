#include "client/site_routing.h"

namespace semap::client {

void RouteToSite(grpc::ClientContext& context, const std::string& site_id) {
  if (!site_id.empty()) context.AddMetadata(kSiteHeader, site_id);
}

}  // namespace semap::client
