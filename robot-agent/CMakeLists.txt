# Sensor sources (the simulator) and `semap-agent`, which streams them to a server.
add_library(semap_sim STATIC
  sim/segment_world.cc
  sim/room_scenario.cc
)
target_include_directories(semap_sim PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_sim PUBLIC semap_core)
semap_warnings(semap_sim)

add_library(semap_agent_lib STATIC frame_to_proto.cc)
target_link_libraries(semap_agent_lib PUBLIC semap_core semap_proto)
target_include_directories(semap_agent_lib PUBLIC "${PROJECT_SOURCE_DIR}")
semap_warnings(semap_agent_lib)

add_executable(semap-agent agent_main.cc)
target_link_libraries(semap-agent PRIVATE semap_agent_lib semap_sim semap_client)
semap_warnings(semap-agent)
