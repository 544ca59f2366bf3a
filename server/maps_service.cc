#include "server/maps_service.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/mapping/map_render.h"
#include "core/sensors/frame_validation.h"
#include "server/conversions.h"
#include "server/site_routing.h"

namespace semap::server {

namespace {

// The sessions to list: `only` if given (and known), else the newest `count` by last frame.
std::vector<const SessionRecord*> SessionsToList(const std::map<std::string, SessionRecord>& sessions,
                                                 std::size_t count, const std::string& only) {
  std::vector<const SessionRecord*> listed;
  if (!only.empty()) {
    if (auto it = sessions.find(only); it != sessions.end()) listed.push_back(&it->second);
    return listed;
  }
  for (const auto& [id, session] : sessions) listed.push_back(&session);
  const std::size_t n = std::min(count, listed.size());
  std::partial_sort(listed.begin(), listed.begin() + static_cast<std::ptrdiff_t>(n), listed.end(),
                    [](const SessionRecord* a, const SessionRecord* b) { return a->last_frame_at > b->last_frame_at; });
  listed.resize(n);
  return listed;
}

}  // namespace

absl::Status MapsService::DescribeSite(const std::string& site_id, std::size_t sessions,
                                       const std::string& session_id, v1::MapInfo* info) {
  if (absl::Status valid = ValidateSiteId(site_id); !valid.ok()) return valid;
  absl::StatusOr<std::map<std::string, DurablePoint>> durable = registry_.DurablePoints(site_id);
  if (!durable.ok()) return durable.status();
  return registry_.ReadSite(site_id, [&](const storage::SiteRecord& record, const SitePipeline& pipeline) {
    info->set_site_id(record.site_id);
    info->set_display_name(record.display_name);
    info->set_resolution(record.resolution_m);
    info->set_created_at(record.created_at);
    const OccupancyGrid& grid = pipeline.grid();
    if (std::optional<CellBounds> bounds = grid.ObservedBounds()) {
      info->set_width(static_cast<uint32_t>(bounds->width()));
      info->set_height(static_cast<uint32_t>(bounds->height()));
      const Eigen::Vector2d origin = grid.CellCorner(bounds->min);
      info->mutable_origin()->set_x(origin.x());
      info->mutable_origin()->set_y(origin.y());
    }
    info->set_known_cells(grid.ObservedCellCount());
    info->set_sessions_total(static_cast<uint32_t>(pipeline.sessions().size()));
    for (const SessionRecord* session : SessionsToList(pipeline.sessions(), sessions, session_id)) {
      v1::SessionInfo* out = info->add_sessions();
      *out = ToProto(*session);
      if (auto stored = durable->find(session->session_id); stored != durable->end()) {
        out->set_durable_sequence(stored->second.sequence);
        // A server that still holds the session's tracks needs nothing replayed (a stream
        // cut by the network, not a restart): the robot resumes after the stored frame.
        const bool replays = stored->second.replay_from == 0 || pipeline.ReplaysOnResume(session->session_id);
        out->set_replay_from(replays ? stored->second.replay_from : stored->second.sequence + 1);
      }
    }
    return absl::OkStatus();
  });
}

grpc::Status MapsService::CreateMap(grpc::ServerContext* context, const v1::CreateMapRequest* request,
                                    v1::MapInfo* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kAdmin); !denied.ok()) return denied;
  if (absl::Status routed = CheckRoutedSite(RoutedSite(*context), request->site_id()); !routed.ok()) {
    return ToGrpcStatus(routed);
  }
  absl::StatusOr<storage::SiteRecord> created =
      registry_.CreateSite(request->site_id(), request->display_name(), request->resolution());
  if (!created.ok()) return ToGrpcStatus(created.status());
  return ToGrpcStatus(DescribeSite(request->site_id(), options_.sessions_listed, "", response));
}

grpc::Status MapsService::ListMaps(grpc::ServerContext* context, const v1::ListMapsRequest*,
                                   v1::ListMapsResponse* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  absl::StatusOr<std::vector<storage::SiteRecord>> sites = registry_.ListSites();
  if (!sites.ok()) return ToGrpcStatus(sites.status());
  // One site that cannot be loaded now does not hide the others: it is listed by its record.
  for (const storage::SiteRecord& site : *sites) {
    v1::MapInfo* info = response->add_maps();
    if (absl::Status s = DescribeSite(site.site_id, options_.sessions_listed_by_list_maps, "", info); !s.ok()) {
      info->Clear();
      info->set_site_id(site.site_id);
      info->set_display_name(site.display_name);
      info->set_resolution(site.resolution_m);
      info->set_created_at(site.created_at);
      info->set_unavailable(absl::StrCat(absl::StatusCodeToString(s.code()), ": ", s.message()));
    }
  }
  const SiteRegistry::StorageHealth storage = registry_.storage_health();
  response->set_storage_failures(storage.failures);
  response->set_storage_failures_in_a_row(storage.failures_in_a_row);
  response->set_last_storage_error(storage.last_error);
  return grpc::Status::OK;
}

grpc::Status MapsService::GetMap(grpc::ServerContext* context, const v1::GetMapRequest* request,
                                 v1::MapInfo* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (request->session_id().size() > FrameLimits{}.max_id_length) {
    return ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrCat("session_id has ", request->session_id().size(), " characters; at most ", FrameLimits{}.max_id_length)));
  }
  return ToGrpcStatus(DescribeSite(request->site_id(), options_.sessions_listed, request->session_id(), response));
}

namespace {

// Every live object seen somewhere, captioned with its name, else "#id"; one standing on a
// surface is a square, captioned with the surface's height.
std::vector<MapMark> ObjectMarks(const ObjectMemory& objects) {
  std::vector<MapMark> marks;
  for (const auto& [id, object] : objects.objects()) {
    if (!object.alive() || !object.last) continue;
    const Standing& standing = object.last->standing;
    const bool raised = standing.known && standing.support == Support::kSurface;
    std::string caption = object.label.empty() ? absl::StrCat("#", id) : object.label;
    if (raised) absl::StrAppend(&caption, absl::StrFormat(" @%.2f m", standing.support_height_m));
    marks.push_back({object.last->position, std::move(caption), !object.label.empty(), raised});
  }
  return marks;
}

// Far beyond any map (StaticMap::Options::max_side_m), and small enough for cell indices.
constexpr double kMaxRegionCoordinateM = 1.0e6;

absl::StatusOr<CellBounds> RegionCells(const v1::Region& region, const OccupancyGrid& grid) {
  for (auto [name, v] : {std::pair{"region.min.x", region.min().x()}, {"region.min.y", region.min().y()},
                         {"region.max.x", region.max().x()}, {"region.max.y", region.max().y()}}) {
    if (!std::isfinite(v) || std::abs(v) > kMaxRegionCoordinateM) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, " is ", v, "; it must be finite and at most ", kMaxRegionCoordinateM, " m in magnitude"));
    }
  }
  if (!(region.min().x() < region.max().x() && region.min().y() < region.max().y())) {
    return absl::InvalidArgumentError("region.min must be below region.max along both x and y");
  }
  const CellIndex min = grid.CellOf({region.min().x(), region.min().y()});
  const CellIndex max = grid.CellOf({region.max().x(), region.max().y()});
  return CellBounds{min, max};
}

}  // namespace

absl::StatusOr<CellBounds> MapsService::RequestedCells(const v1::GetStaticMapRequest& request,
                                                       const OccupancyGrid& grid) const {
  std::optional<CellBounds> window;
  if (request.has_region()) {
    absl::StatusOr<CellBounds> cells = RegionCells(request.region(), grid);
    if (!cells.ok()) return cells.status();
    window = *cells;
  }
  const std::optional<CellBounds> bounds = RasterBounds(grid, window);
  if (!bounds) {
    if (!grid.ObservedBounds()) {
      return absl::FailedPreconditionError(
          absl::StrCat("site '", request.site_id(), "' has no mapped cells yet; stream frames to it first"));
    }
    return absl::OutOfRangeError(absl::StrCat("no mapped cell of site '", request.site_id(), "' lies in the region"));
  }
  const uint64_t scale = request.format() == v1::MAP_FORMAT_PNG && request.draw_objects() ? kMarkedMapScale : 1;
  const uint64_t cells = static_cast<uint64_t>(bounds->width()) * bounds->height() * scale * scale;
  if (cells > options_.max_response_cells) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "the map asked for is ", bounds->width(), " x ", bounds->height(), " cells", scale > 1 ? " drawn twice as large" : "",
        " and an answer holds at most ", options_.max_response_cells, " cells; ask for a part with region"));
  }
  return *bounds;
}

grpc::Status MapsService::GetStaticMap(grpc::ServerContext* context, const v1::GetStaticMapRequest* request,
                                       v1::StaticMap* response) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kRead); !denied.ok()) return denied;
  if (absl::Status valid = ValidateSiteId(request->site_id()); !valid.ok()) return ToGrpcStatus(valid);
  const v1::MapFormat format =
      request->format() == v1::MAP_FORMAT_UNSPECIFIED ? v1::MAP_FORMAT_PGM_YAML : request->format();
  if (!v1::MapFormat_IsValid(format)) {
    return ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrCat("format is ", static_cast<int>(format), "; use PGM_YAML, PNG or RAW")));
  }
  RasterMap raster;
  std::vector<MapMark> marks;
  absl::Status read = registry_.ReadSite(request->site_id(), [&](const storage::SiteRecord&,
                                                                 const SitePipeline& pipeline) {
    absl::StatusOr<CellBounds> cells = RequestedCells(*request, pipeline.grid());
    if (!cells.ok()) return cells.status();
    raster = RasteriseCells(pipeline.grid(), *cells);
    if (request->draw_objects()) marks = ObjectMarks(pipeline.objects());
    return absl::OkStatus();
  });
  if (!read.ok()) return ToGrpcStatus(read);
  response->set_format(format);
  response->set_resolution(raster.resolution);
  response->set_width(static_cast<uint32_t>(raster.width));
  response->set_height(static_cast<uint32_t>(raster.height));
  response->mutable_origin()->set_x(raster.origin.x());
  response->mutable_origin()->set_y(raster.origin.y());
  absl::StatusOr<std::vector<uint8_t>> bytes;
  switch (format) {
    case v1::MAP_FORMAT_PNG: bytes = request->draw_objects() ? EncodeMarkedPng(raster, marks, kMarkedMapScale) : EncodePng(raster); break;
    case v1::MAP_FORMAT_RAW:
      bytes = std::vector<uint8_t>(raster.cells.begin(), raster.cells.end());
      break;
    default: {
      bytes = EncodePgm(raster);
      const std::string image = request->image_name().empty() ? "map.pgm" : request->image_name();
      if (image.find('\n') != std::string::npos || image.size() > 255) {
        return ToGrpcStatus(absl::InvalidArgumentError("image_name must be one line of at most 255 characters"));
      }
      response->set_yaml(MapServerYaml(raster, image));
      break;
    }
  }
  if (!bytes.ok()) return ToGrpcStatus(bytes.status());
  response->set_data(bytes->data(), bytes->size());
  return grpc::Status::OK;
}

grpc::Status MapsService::DeleteMap(grpc::ServerContext* context, const v1::DeleteMapRequest* request,
                                    v1::DeleteMapResponse*) {
  if (grpc::Status denied = auth_.Authorise(*context, Permission::kAdmin); !denied.ok()) return denied;
  if (absl::Status valid = ValidateSiteId(request->site_id()); !valid.ok()) return ToGrpcStatus(valid);
  return ToGrpcStatus(registry_.DeleteSite(request->site_id()));
}

}  // namespace semap::server
