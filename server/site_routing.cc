#include "server/site_routing.h"

#include "absl/strings/str_cat.h"
#include "client/site_routing.h"

namespace semap::server {

std::string RoutedSite(const grpc::ServerContextBase& context) {
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find(client::kSiteHeader);
  return it == metadata.end() ? std::string() : std::string(it->second.data(), it->second.size());
}

absl::Status CheckRoutedSite(const std::string& routed, const std::string& site_id) {
  if (routed.empty() || routed == site_id) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      "the call was routed for site '", routed, "' (", client::kSiteHeader, ") but is about site '", site_id,
      "'; the header must name the site of the request"));
}

absl::Status ExplainRouting(const absl::Status& status, const std::string& routed, const std::string& site_id) {
  if (!absl::IsNotFound(status) || routed.empty() || routed == site_id) return status;
  return absl::NotFoundError(absl::StrCat(status.message(), " on this server; the stream was routed for site '", routed,
                                          "' (", client::kSiteHeader, "): through a router a stream carries one site's frames"));
}

}  // namespace semap::server
