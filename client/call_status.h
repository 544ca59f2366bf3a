#ifndef SEMAP_CLIENT_CALL_STATUS_H_
#define SEMAP_CLIENT_CALL_STATUS_H_

#include <chrono>
#include <string>

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace semap::client {

// How long a unary call may take before it fails with DEADLINE_EXCEEDED.
inline constexpr auto kCallTimeout = std::chrono::seconds(30);

// The server's status as an absl::Status; "cannot reach" statuses name the address.
absl::Status FromGrpc(const grpc::Status& status, const std::string& address);

}  // namespace semap::client

#endif  // SEMAP_CLIENT_CALL_STATUS_H_
