#ifndef SEMAP_CLIENT_SITE_ROUTING_H_
#define SEMAP_CLIENT_SITE_ROUTING_H_

#include <string>

#include <grpcpp/client_context.h>

namespace semap::client {

// The metadata header naming the site a call is about. A router in front of several
// semap-servers (deploy/nginx/semap.conf: nginx hashes it, consistently) sends every call
// of one site to the one server that owns it; a server refuses a new site other than the
// one it names (server/site_routing.h).
inline constexpr char kSiteHeader[] = "x-semap-site";

// Names the site on the call, if there is one to name.
void RouteToSite(grpc::ClientContext& context, const std::string& site_id);

}  // namespace semap::client

#endif  // SEMAP_CLIENT_SITE_ROUTING_H_
