#include "client/semap_client.h"

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <cstdlib>
#include <mutex>
#include <thread>

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/client_interceptor.h>

#include "client/address.h"
#include "absl/strings/str_cat.h"
#include "client/call_status.h"
#include "client/site_routing.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace semap::client {
namespace {

void SetDeadline(grpc::ClientContext& context) {
  context.set_deadline(std::chrono::system_clock::now() + kCallTimeout);
}

}  // namespace

// Adds the bearer token to every call's metadata: the same on plain TCP (loopback tests)
// and TLS, where gRPC's own call credentials refuse plain channels.
class BearerInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit BearerInterceptor(std::string header) : header_(std::move(header)) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->emplace("authorization", header_);
    }
    methods->Proceed();
  }

 private:
  const std::string header_;
};

class BearerInterceptorFactory final : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerInterceptorFactory(const std::string& token) : header_(absl::StrCat("Bearer ", token)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(grpc::experimental::ClientRpcInfo*) override {
    return new BearerInterceptor(header_);
  }

 private:
  const std::string header_;
};

ChannelSecurity SecurityFromEnvironment() {
  ChannelSecurity security;
  if (const char* token = std::getenv("SEMAP_TOKEN"); token && *token) security.token = token;
  if (const char* ca = std::getenv("SEMAP_TLS_CA"); ca && *ca) {
    std::ifstream in(ca, std::ios::binary);
    std::stringstream pem;
    pem << in.rdbuf();
    security.tls_root_pem = pem.str();
    if (!in || security.tls_root_pem.empty()) {
      std::cerr << "semap: SEMAP_TLS_CA=" << ca << " cannot be read; TLS connections will fail\n";
      security.tls_root_pem = "unreadable";  // still TLS, never silently plain TCP
    }
  }
  return security;
}

absl::Status CheckTokenTransport(const std::string& address, const ChannelSecurity& security) {
  if (security.token.empty() || !security.tls_root_pem.empty() || IsLoopbackAddress(address)) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat(
      "refusing to send the token ($SEMAP_TOKEN) to ", address, " over plain TCP, where anyone on the way can read it; "
      "set $SEMAP_TLS_CA to the server's CA certificate (docs/security.md)"));
}

std::shared_ptr<grpc::Channel> OpenChannel(const std::string& address, const ChannelSecurity& security) {
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!security.tls_root_pem.empty()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = security.tls_root_pem;
    credentials = grpc::SslCredentials(ssl);
  }
  if (absl::Status transport = CheckTokenTransport(address, security); !transport.ok()) {
    std::cerr << "semap: " << transport.message() << "\n";
    return grpc::CreateChannel(address, credentials);  // the calls go without the token
  }
  if (security.token.empty()) return grpc::CreateChannel(address, credentials);
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<BearerInterceptorFactory>(security.token));
  return grpc::experimental::CreateCustomChannelWithInterceptors(address, credentials, grpc::ChannelArguments(),
                                                                 std::move(interceptors));
}

std::string ResolveServerAddress(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("SEMAP_SERVER"); env && *env) return env;
  return "127.0.0.1:50051";
}

SemapClient::SemapClient(const std::string& address, const ChannelSecurity& security)
    : address_(address), channel_(OpenChannel(address, security)), maps_(v1::Maps::NewStub(channel_)) {}

absl::StatusOr<std::string> SemapClient::Health() {
  auto stub = grpc::health::v1::Health::NewStub(channel_);
  grpc::ClientContext context;
  SetDeadline(context);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, address_);
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
}

absl::StatusOr<v1::MapInfo> SemapClient::CreateMap(const std::string& site_id,
                                                   const std::string& display_name,
                                                   double resolution) {
  grpc::ClientContext context;
  SetDeadline(context);
  RouteToSite(context, site_id);
  v1::CreateMapRequest request;
  request.set_site_id(site_id);
  request.set_display_name(display_name);
  request.set_resolution(resolution);
  v1::MapInfo response;
  grpc::Status status = maps_->CreateMap(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, address_);
  return response;
}

absl::StatusOr<v1::ListMapsResponse> SemapClient::ListMaps() {
  grpc::ClientContext context;
  SetDeadline(context);
  v1::ListMapsResponse response;
  grpc::Status status = maps_->ListMaps(&context, v1::ListMapsRequest(), &response);
  if (!status.ok()) return FromGrpc(status, address_);
  return response;
}

absl::StatusOr<v1::MapInfo> SemapClient::GetMap(const std::string& site_id, const std::string& session_id) {
  grpc::ClientContext context;
  SetDeadline(context);
  RouteToSite(context, site_id);
  v1::GetMapRequest request;
  request.set_site_id(site_id);
  request.set_session_id(session_id);
  v1::MapInfo response;
  grpc::Status status = maps_->GetMap(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, address_);
  return response;
}

absl::StatusOr<v1::StaticMap> SemapClient::GetStaticMap(const std::string& site_id,
                                                        v1::MapFormat format,
                                                        const std::string& image_name, bool draw_objects) {
  v1::GetStaticMapRequest request;
  request.set_site_id(site_id);
  request.set_format(format);
  request.set_image_name(image_name);
  request.set_draw_objects(draw_objects);
  return GetStaticMap(request);
}

absl::StatusOr<v1::StaticMap> SemapClient::GetStaticMap(const v1::GetStaticMapRequest& request) {
  grpc::ClientContext context;
  SetDeadline(context);
  RouteToSite(context, request.site_id());
  v1::StaticMap response;
  grpc::Status status = maps_->GetStaticMap(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, address_);
  return response;
}

absl::Status SemapClient::DeleteMap(const std::string& site_id) {
  grpc::ClientContext context;
  SetDeadline(context);
  RouteToSite(context, site_id);
  v1::DeleteMapRequest request;
  request.set_site_id(site_id);
  v1::DeleteMapResponse response;
  return FromGrpc(maps_->DeleteMap(&context, request, &response), address_);
}

StreamSummary StreamFrames(grpc::Channel& channel,
                           const std::function<std::optional<v1::SensorFrame>()>& next,
                           const std::function<void(const v1::PerceptionEvent&)>& on_event) {
  StreamSummary summary;
  auto stub = v1::Ingest::NewStub(std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}));
  grpc::ClientContext context;
  // The first frame names the stream's site for a router (client/site_routing.h): a
  // stream carries the frames of one site.
  std::optional<v1::SensorFrame> frame = next();
  if (frame) RouteToSite(context, frame->site_id());
  auto stream = stub->StreamFrames(&context);

  // Events are read on their own thread so that the server's answers never wait for the
  // next frame to be produced.
  std::thread reader([&] {
    v1::PerceptionEvent event;
    while (stream->Read(&event)) {
      ++summary.events_received;
      if (event.has_frame_accepted()) {
        ++summary.frames_accepted;
        summary.durable_sequence = event.frame_accepted().durable_sequence();
      } else if (event.has_frame_rejected()) {
        ++summary.frames_rejected;
        summary.rejections.push_back(event.frame_rejected());
      }
      if (on_event) on_event(event);
    }
  });
  for (; frame; frame = next()) {
    if (!stream->Write(*frame)) break;  // the server ended the call; Finish says why
    ++summary.frames_sent;
  }
  stream->WritesDone();
  reader.join();
  const grpc::Status status = stream->Finish();
  summary.status = status.ok() ? absl::OkStatus()
                               : absl::Status(static_cast<absl::StatusCode>(status.error_code()),
                                              status.error_message());
  return summary;
}

}  // namespace semap::client
