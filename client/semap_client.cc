#include "client/semap_client.h"

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>

#include "absl/strings/str_cat.h"
#include "client/call_status.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace semap::client {
namespace {

void SetDeadline(grpc::ClientContext& context) {
  context.set_deadline(std::chrono::system_clock::now() + kCallTimeout);
}

}  // namespace

std::string ResolveServerAddress(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("SEMAP_SERVER"); env && *env) return env;
  return "127.0.0.1:50051";
}

SemapClient::SemapClient(const std::string& address)
    : address_(address),
      channel_(grpc::CreateChannel(address, grpc::InsecureChannelCredentials())),
      maps_(v1::Maps::NewStub(channel_)) {}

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

absl::StatusOr<v1::MapInfo> SemapClient::GetMap(const std::string& site_id) {
  grpc::ClientContext context;
  SetDeadline(context);
  v1::GetMapRequest request;
  request.set_site_id(site_id);
  v1::MapInfo response;
  grpc::Status status = maps_->GetMap(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, address_);
  return response;
}

absl::StatusOr<v1::StaticMap> SemapClient::GetStaticMap(const std::string& site_id,
                                                        v1::MapFormat format,
                                                        const std::string& image_name, bool draw_objects) {
  grpc::ClientContext context;
  SetDeadline(context);
  v1::GetStaticMapRequest request;
  request.set_site_id(site_id);
  request.set_format(format);
  request.set_image_name(image_name);
  request.set_draw_objects(draw_objects);
  v1::StaticMap response;
  grpc::Status status = maps_->GetStaticMap(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, address_);
  return response;
}

absl::Status SemapClient::DeleteMap(const std::string& site_id) {
  grpc::ClientContext context;
  SetDeadline(context);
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
  while (std::optional<v1::SensorFrame> frame = next()) {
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
