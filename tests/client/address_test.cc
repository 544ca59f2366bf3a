// Which addresses are this machine's own, decided on the parsed address, and the client's
// refusal to send a token anywhere else over plain TCP (docs/security.md).

#include "client/address.h"

#include <gtest/gtest.h>

#include "client/semap_client.h"

namespace semap::client {
namespace {

TEST(Address, LoopbackIsDecidedOnTheParsedAddress) {
  for (const char* local : {"127.0.0.1:50051", "127.5.6.7:1", "localhost:50051", "LOCALHOST:1", "[::1]:50051", "::1",
                            "[::ffff:127.0.0.1]:9", "ipv4:127.0.0.1:50051", "dns:///localhost:50051",
                            "unix:/tmp/semap.sock"}) {
    EXPECT_TRUE(IsLoopbackAddress(local)) << local;
  }
  // Names and addresses that only look local: a host name starting "127.", the any
  // address, other hosts, an IPv4-mapped address outside 127/8.
  for (const char* remote : {"127.example.com:50051", "127.0.0.1.example.com:1", "0.0.0.0:50051", "[::]:50051",
                             "10.0.0.1:50051", "192.168.1.2:1", "[::ffff:10.0.0.1]:9", "semap.example.com:443",
                             "localhost.example.com:1", "[fe80::1]:1", "ipv4:127.0.0.1:50051,10.0.0.1:50051",
                             "ipv6:[::1]:1,[2001:db8::1]:1"}) {
    EXPECT_FALSE(IsLoopbackAddress(remote)) << remote;
  }
}

TEST(Address, ATokenGoesOverPlainTcpOnlyToThisMachine) {
  ChannelSecurity token_only;
  token_only.token = "s3cret";
  EXPECT_TRUE(CheckTokenTransport("127.0.0.1:50051", token_only).ok());
  const absl::Status refused = CheckTokenTransport("10.0.0.1:50051", token_only);
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.message().find("SEMAP_TLS_CA"), absl::string_view::npos) << refused.message();
  EXPECT_EQ(refused.message().find("s3cret"), absl::string_view::npos) << "the token itself is never printed";
  ChannelSecurity with_tls = token_only;
  with_tls.tls_root_pem = "-----BEGIN CERTIFICATE-----";
  EXPECT_TRUE(CheckTokenTransport("10.0.0.1:50051", with_tls).ok());
  EXPECT_TRUE(CheckTokenTransport("10.0.0.1:50051", ChannelSecurity{}).ok());  // no token, nothing to protect
}

}  // namespace
}  // namespace semap::client
