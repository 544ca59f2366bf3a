# The C++ client library and the `semap` command-line tool.
add_library(semap_client STATIC semap_client.cc objects_client.cc call_status.cc address.cc site_routing.cc)
target_include_directories(semap_client PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_client PUBLIC semap_proto gRPC::grpc++ absl::status absl::statusor)
semap_warnings(semap_client)

add_executable(semap semap_cli.cc object_commands.cc)
target_link_libraries(semap PRIVATE semap_client semap_flags absl::time)
semap_warnings(semap)
