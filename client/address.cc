#include "client/address.h"

#include <arpa/inet.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/string_view.h"

namespace semap::client {
namespace {

// The host part of "host:port", "[v6]:port", or a bare host.
std::string HostOf(absl::string_view address) {
  for (absl::string_view scheme : {"dns:///", "dns:", "ipv4:", "ipv6:"}) {
    if (absl::StartsWith(address, scheme)) {
      address.remove_prefix(scheme.size());
      break;
    }
  }
  if (absl::StartsWith(address, "[")) {
    const auto close = address.find(']');
    return std::string(address.substr(1, close == absl::string_view::npos ? absl::string_view::npos : close - 1));
  }
  // One colon: host:port. More than one and no brackets: a bare IPv6 address.
  const auto colon = address.rfind(':');
  if (colon != absl::string_view::npos && address.find(':') == colon) return std::string(address.substr(0, colon));
  return std::string(address);
}

}  // namespace

bool IsLoopbackAddress(const std::string& address) {
  if (absl::StartsWith(address, "unix:") || absl::StartsWith(address, "unix-abstract:")) return true;
  // "ipv4:a,b" lists several addresses, any of which the channel may use: not judged.
  if (address.find(',') != std::string::npos) return false;
  const std::string host = absl::AsciiStrToLower(HostOf(address));
  if (host == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) != 1) return false;  // a name other than localhost
  std::array<uint8_t, 16> bytes{};
  std::memcpy(bytes.data(), &v6, bytes.size());
  constexpr std::array<uint8_t, 16> kLoopback{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  if (bytes == kLoopback) return true;
  // ::ffff:a.b.c.d, an IPv4 address in IPv6 form.
  const bool mapped = std::all_of(bytes.begin(), bytes.begin() + 10, [](uint8_t b) { return b == 0; }) &&
                      bytes[10] == 0xff && bytes[11] == 0xff;
  return mapped && bytes[12] == 127;
}

}  // namespace semap::client
