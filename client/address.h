#ifndef SEMAP_CLIENT_ADDRESS_H_
#define SEMAP_CLIENT_ADDRESS_H_

#include <string>

namespace semap::client {

// Whether a "host:port" address (gRPC's form; an IPv6 host in brackets, a "dns:" or
// "ipv4:"/"ipv6:" scheme allowed) names this machine only: "localhost", an IPv4 address in
// 127.0.0.0/8, or ::1 (also as ::ffff:127.x.y.z). Decided on the parsed address, so that
// a name such as "127.example.com" is not taken for loopback; a unix socket is local too.
// A list of addresses ("ipv4:127.0.0.1:1,10.0.0.1:1") is not loopback.
bool IsLoopbackAddress(const std::string& address);

}  // namespace semap::client

#endif  // SEMAP_CLIENT_ADDRESS_H_
