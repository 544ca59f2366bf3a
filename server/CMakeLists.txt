# The gRPC services, per-site session management and the semap-server binary.
add_library(semap_server_lib STATIC
  access_policy.cc
  conversions.cc
  object_conversions.cc
  question_conversions.cc
  object_event_hub.cc
  site_registry.cc
  site_registry_upkeep.cc
  perception_conversions.cc
  stream_roster.cc
  ingest_service.cc
  watch_call.cc
  maps_service.cc
  objects_service.cc
  server_options.cc
  site_routing.cc
)
target_include_directories(semap_server_lib PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_server_lib PUBLIC semap_core semap_storage semap_proto gRPC::grpc++ OpenSSL::Crypto semap_flags
  semap_client)
semap_warnings(semap_server_lib)

add_executable(semap-server main.cc)
target_link_libraries(semap-server PRIVATE semap_server_lib gRPC::grpc++_reflection)
semap_warnings(semap-server)

add_executable(semap-admin admin_main.cc)
target_link_libraries(semap-admin PRIVATE semap_storage semap_flags absl::str_format)
semap_warnings(semap-admin)
