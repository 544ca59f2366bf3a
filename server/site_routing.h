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
// router the call reached the server that owns the routed site, so a new site of another
// one would be made where the router never sends its calls.
absl::Status CheckRoutedSite(const std::string& routed, const std::string& site_id);

// `status`, saying also that the call was routed for another site when it was: behind a
// router a frame of another site than the stream's reaches a server that may not hold it,
// and its NOT_FOUND should say why.
absl::Status ExplainRouting(const absl::Status& status, const std::string& routed, const std::string& site_id);

}  // namespace semap::server

#endif  // SEMAP_SERVER_SITE_ROUTING_H_
