# Sensor sources (the simulator, real-log replay) and `semap-agent`, which streams them.

# The simulator's world file format, parsed from JSON by protobuf.
add_library(semap_sim_proto STATIC)
target_sources(semap_sim_proto PRIVATE sim/world_file.proto)
target_link_libraries(semap_sim_proto PUBLIC protobuf::libprotobuf)
set(SEMAP_SIM_PROTO_OUT "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${SEMAP_SIM_PROTO_OUT}/robot-agent")
target_include_directories(semap_sim_proto PUBLIC "${SEMAP_SIM_PROTO_OUT}")
protobuf_generate(TARGET semap_sim_proto LANGUAGE cpp
  IMPORT_DIRS "${PROJECT_SOURCE_DIR}" PROTOC_OUT_DIR "${SEMAP_SIM_PROTO_OUT}")

add_library(semap_sim STATIC
  sim/segment_world.cc
  sim/room_scenario.cc
  sim/shape.cc
  sim/catalogue.cc
  sim/world.cc
  sim/sensors.cc
  sim/trajectory.cc
  sim/scenario.cc
  sim/render.cc
  sim/truth_mapping.cc
)
target_include_directories(semap_sim PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_sim PUBLIC semap_core absl::strings PRIVATE semap_sim_proto opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_definitions(semap_sim PRIVATE SEMAP_WORLD_DIR="${CMAKE_CURRENT_SOURCE_DIR}/sim/worlds")
semap_warnings(semap_sim)

add_library(semap_replay STATIC replay/carmen_log.cc replay/pcd_frames.cc)
target_include_directories(semap_replay PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_replay PUBLIC semap_core absl::strings absl::time PRIVATE semap_rgbd ZLIB::ZLIB)
semap_warnings(semap_replay)

add_library(semap_agent_lib STATIC frame_to_proto.cc kept_frames.cc resuming_streamer.cc look_again.cc)
target_link_libraries(semap_agent_lib PUBLIC semap_core semap_proto semap_client semap_sim)
target_include_directories(semap_agent_lib PUBLIC "${PROJECT_SOURCE_DIR}")
semap_warnings(semap_agent_lib)

add_executable(semap-agent agent_main.cc)
target_link_libraries(semap-agent PRIVATE semap_agent_lib semap_sim semap_replay semap_client semap_flags)
semap_warnings(semap-agent)
