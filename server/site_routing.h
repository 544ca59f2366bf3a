#ifndef SEMAP_SERVER_SITE_ROUTING_H_
#define SEMAP_SERVER_SITE_ROUTING_H_

#include <string>

#include <grpcpp/server_context.h>

#include "absl/status/status.h"

namespace semap::server {

// The site a call's router header (client/site_routing.h) names; empty when it names none
// (a client talking to this server directly).
std::string RoutedSite(const grpc::ServerContextBase& context);

// INVALID_ARGUMENT when the call was routed for another site than `site_id`: behind a
// router the call reached the server that owns the routed site, so a frame or a new site
// of another one would land where that site does not live.
absl::Status CheckRoutedSite(const std::string& routed, const std::string& site_id);

}  // namespace semap::server

#endif  // SEMAP_SERVER_SITE_ROUTING_H_
