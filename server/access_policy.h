#ifndef SEMAP_SERVER_ACCESS_POLICY_H_
#define SEMAP_SERVER_ACCESS_POLICY_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <grpcpp/server_context.h>

#include "absl/status/statusor.h"

namespace semap::server {

// Who may call what (docs/security.md). Each RPC needs one permission; each role grants
// some:
//   agent   ingest, read          a robot streams, and reads its session to resume
//   planner read                  maps and objects, nothing changed
//   user    read, name            people name objects
//   admin   everything            creating and deleting maps
enum class Role { kAgent, kPlanner, kUser, kAdmin };
enum class Permission { kIngest, kRead, kName, kAdmin };

bool Grants(Role role, Permission permission);
std::string RoleName(Role role);

// Per-call bearer tokens ("authorization: Bearer <token>" metadata), each for one role,
// from a tokens file. With no tokens configured every call is allowed (a server on
// loopback for one user). Tokens are kept only as SHA-256 digests, compared in constant
// time, and never logged.
class CallAuthoriser {
 public:
  struct Token {
    Role role;
    std::array<uint8_t, 32> digest;
  };

  CallAuthoriser() = default;  // allows every call
  explicit CallAuthoriser(std::vector<Token> tokens) : tokens_(std::move(tokens)) {}

  // Reads "ROLE TOKEN" lines ('#' starts a comment); roles are agent, planner, user,
  // admin; a token is 16 to 256 printable characters without spaces. INVALID_ARGUMENT
  // names the line (never the token).
  static absl::StatusOr<CallAuthoriser> FromFile(const std::string& path);
  static Token MakeToken(Role role, const std::string& secret);

  // OK, UNAUTHENTICATED (no or unknown token) or PERMISSION_DENIED (the token's role does
  // not grant `permission`).
  grpc::Status Authorise(const grpc::ServerContextBase& context, Permission permission) const;
  bool enabled() const { return !tokens_.empty(); }

 private:
  std::vector<Token> tokens_;
};

}  // namespace semap::server

#endif  // SEMAP_SERVER_ACCESS_POLICY_H_
