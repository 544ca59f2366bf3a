#ifndef SEMAP_CLIENT_SEMAP_CLIENT_H_
#define SEMAP_CLIENT_SEMAP_CLIENT_H_

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/channel.h>

#include "absl/status/statusor.h"
#include "semap/v1/ingest.grpc.pb.h"
#include "semap/v1/maps.grpc.pb.h"

namespace semap::client {

// The server address: `flag` if given, else $SEMAP_SERVER, else 127.0.0.1:50051.
std::string ResolveServerAddress(const std::string& flag);

// How to reach a server that protects itself (docs/security.md): TLS with these root
// certificates (PEM text; empty: plain TCP), and a bearer token sent with every call
// (empty: none).
struct ChannelSecurity {
  std::string tls_root_pem;
  std::string token;
};
// From the environment: $SEMAP_TLS_CA (a PEM file of the CA that signed the server's
// certificate) and $SEMAP_TOKEN. A CA file that cannot be read is reported on stderr, and
// calls then fail the TLS handshake.
ChannelSecurity SecurityFromEnvironment();
// A channel to `address` with that security.
std::shared_ptr<grpc::Channel> OpenChannel(const std::string& address, const ChannelSecurity& security);
// A token goes only over TLS, or to this machine (client::IsLoopbackAddress): elsewhere
// FAILED_PRECONDITION saying why. OpenChannel then sends the calls without it.
absl::Status CheckTokenTransport(const std::string& address, const ChannelSecurity& security);

// A small synchronous client of the v1 API. Calls fail with the server's status, or
// UNAVAILABLE / DEADLINE_EXCEEDED naming the address when the server cannot be reached.
class SemapClient {
 public:
  explicit SemapClient(const std::string& address) : SemapClient(address, SecurityFromEnvironment()) {}
  SemapClient(const std::string& address, const ChannelSecurity& security);

  const std::string& address() const { return address_; }
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }

  // "SERVING" or "NOT_SERVING" as grpc.health.v1 reports it.
  absl::StatusOr<std::string> Health();
  absl::StatusOr<v1::MapInfo> CreateMap(const std::string& site_id, const std::string& display_name,
                                        double resolution);
  absl::StatusOr<v1::ListMapsResponse> ListMaps();
  // The site with its newest sessions, or only `session_id`'s if given.
  absl::StatusOr<v1::MapInfo> GetMap(const std::string& site_id, const std::string& session_id = "");
  absl::StatusOr<v1::StaticMap> GetStaticMap(const std::string& site_id, v1::MapFormat format,
                                             const std::string& image_name = "", bool draw_objects = false);
  // Any request, e.g. one part of a large map (GetStaticMapRequest.region).
  absl::StatusOr<v1::StaticMap> GetStaticMap(const v1::GetStaticMapRequest& request);
  absl::Status DeleteMap(const std::string& site_id);

 private:
  std::string address_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Maps::Stub> maps_;
};

// What one StreamFrames call did.
struct StreamSummary {
  uint64_t frames_sent = 0;
  uint64_t frames_accepted = 0;
  uint64_t frames_rejected = 0;
  uint64_t events_received = 0;
  uint64_t durable_sequence = 0;  // last durable_sequence the server reported
  std::vector<v1::FrameRejected> rejections;
  absl::Status status;            // how the call ended
};

// Streams frames from `next` (nullopt = no more) on one call, reading events as they
// come; `on_event` (optional) sees each one. Writes block while the server is busy, so a
// source that produces faster than the server processes is slowed down, not buffered.
StreamSummary StreamFrames(grpc::Channel& channel,
                           const std::function<std::optional<v1::SensorFrame>()>& next,
                           const std::function<void(const v1::PerceptionEvent&)>& on_event = {});

}  // namespace semap::client

#endif  // SEMAP_CLIENT_SEMAP_CLIENT_H_
