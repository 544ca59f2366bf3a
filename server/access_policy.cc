#include "server/access_policy.h"

#include <fstream>
#include <optional>

#include <openssl/crypto.h>
#include <openssl/sha.h>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace semap::server {
namespace {

constexpr std::size_t kMinTokenLength = 16;  // guessing 16 random characters is hopeless
constexpr std::size_t kMaxTokenLength = 256;
constexpr absl::string_view kBearer = "Bearer ";

std::optional<Role> RoleNamed(absl::string_view name) {
  if (name == "agent") return Role::kAgent;
  if (name == "planner") return Role::kPlanner;
  if (name == "user") return Role::kUser;
  if (name == "admin") return Role::kAdmin;
  return std::nullopt;
}

absl::Status CheckSecret(absl::string_view secret) {
  if (secret.size() < kMinTokenLength || secret.size() > kMaxTokenLength) {
    return absl::InvalidArgumentError(absl::StrCat("a token has ", secret.size(), " characters; it needs ",
                                                   kMinTokenLength, " to ", kMaxTokenLength));
  }
  for (char c : secret) {
    if (!absl::ascii_isgraph(static_cast<unsigned char>(c))) {
      return absl::InvalidArgumentError("a token must be printable characters without spaces");
    }
  }
  return absl::OkStatus();
}

}  // namespace

bool Grants(Role role, Permission permission) {
  switch (role) {
    case Role::kAdmin: return true;
    case Role::kUser: return permission == Permission::kRead || permission == Permission::kName;
    case Role::kPlanner: return permission == Permission::kRead;
    case Role::kAgent: return permission == Permission::kIngest || permission == Permission::kRead;
  }
  return false;
}

std::string RoleName(Role role) {
  switch (role) {
    case Role::kAgent: return "agent";
    case Role::kPlanner: return "planner";
    case Role::kUser: return "user";
    case Role::kAdmin: return "admin";
  }
  return "?";
}

CallAuthoriser::Token CallAuthoriser::MakeToken(Role role, const std::string& secret) {
  Token token{role, {}};
  SHA256(reinterpret_cast<const unsigned char*>(secret.data()), secret.size(), token.digest.data());
  return token;
}

absl::StatusOr<CallAuthoriser> CallAuthoriser::FromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("tokens file ", path, " cannot be read"));
  std::vector<Token> tokens;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string text(absl::StripAsciiWhitespace(line.substr(0, line.find('#'))));
    if (text.empty()) continue;
    const std::vector<std::string> fields = absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    const std::optional<Role> role = fields.empty() ? std::nullopt : RoleNamed(fields[0]);
    if (fields.size() != 2 || !role) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ":", number, ": expected 'ROLE TOKEN' with ROLE agent, planner, user or admin"));
    }
    if (absl::Status s = CheckSecret(fields[1]); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": ", s.message()));
    }
    tokens.push_back(MakeToken(*role, fields[1]));
  }
  if (tokens.empty()) return absl::InvalidArgumentError(absl::StrCat(path, " holds no token"));
  return CallAuthoriser(std::move(tokens));
}

grpc::Status CallAuthoriser::Authorise(const grpc::ServerContextBase& context, Permission permission) const {
  if (tokens_.empty()) return grpc::Status::OK;
  const auto& metadata = context.client_metadata();
  auto header = metadata.find("authorization");
  if (header == metadata.end()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "this server needs a token: send metadata 'authorization: Bearer <token>'");
  }
  const absl::string_view value(header->second.data(), header->second.size());
  if (!absl::StartsWith(value, kBearer)) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "the authorization metadata must be 'Bearer <token>'");
  }
  const absl::string_view secret = value.substr(kBearer.size());
  std::array<uint8_t, 32> digest;
  SHA256(reinterpret_cast<const unsigned char*>(secret.data()), secret.size(), digest.data());
  // Every token is compared, each in constant time, so that timing tells nothing of which
  // one (or how much of one) matched.
  const Token* match = nullptr;
  for (const Token& token : tokens_) {
    if (CRYPTO_memcmp(token.digest.data(), digest.data(), digest.size()) == 0) match = &token;
  }
  if (match == nullptr) return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "the token is not known to this server");
  if (!Grants(match->role, permission)) {
    return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                        absl::StrCat("the ", RoleName(match->role), " role may not make this call (docs/security.md)"));
  }
  return grpc::Status::OK;
}

}  // namespace semap::server
