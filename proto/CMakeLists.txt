# The v1 API contract, compiled once into one library that server, client and agent share.
set(SEMAP_PROTOS
  semap/v1/common.proto
  semap/v1/ingest.proto
  semap/v1/maps.proto
  semap/v1/objects.proto
  grpc/health/v1/health.proto
)
add_library(semap_proto STATIC)
target_sources(semap_proto PRIVATE ${SEMAP_PROTOS})
target_link_libraries(semap_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set(SEMAP_PROTO_OUT "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${SEMAP_PROTO_OUT}")
target_include_directories(semap_proto PUBLIC "${SEMAP_PROTO_OUT}")
protobuf_generate(TARGET semap_proto LANGUAGE cpp
  IMPORT_DIRS "${CMAKE_CURRENT_SOURCE_DIR}" PROTOC_OUT_DIR "${SEMAP_PROTO_OUT}")
protobuf_generate(TARGET semap_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS "${CMAKE_CURRENT_SOURCE_DIR}" PROTOC_OUT_DIR "${SEMAP_PROTO_OUT}")
