# libFuzzer targets (clang only: the `fuzz` preset). Each is compiled from the sources it
# exercises, with AddressSanitizer and UBSan, and is run by ctest for a bounded time on
# its committed seed corpus (fuzz/corpus/NAME); a crash fails the test and leaves the
# input in the build directory, to be fixed and kept in the corpus as a regression.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SEMAP_FUZZ needs clang (cmake --preset fuzz)")
endif()

set(SEMAP_FUZZ_SECONDS 20 CACHE STRING "How long ctest runs each fuzz target")
set(SEMAP_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

function(semap_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cc ${F_SOURCES})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${SEMAP_FUZZ_FLAGS} -g -O1)
  target_link_options(${name} PRIVATE ${SEMAP_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE ${F_LIBS} absl::status absl::statusor absl::strings Eigen3::Eigen)
  set(work "${CMAKE_CURRENT_BINARY_DIR}/${name}.work")
  file(MAKE_DIRECTORY "${work}/corpus")
  add_test(NAME Fuzz.${name}
           COMMAND ${name} -max_total_time=${SEMAP_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -artifact_prefix=${work}/ ${work}/corpus
                   "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set_tests_properties(Fuzz.${name} PROPERTIES TIMEOUT 600)
endfunction()

semap_fuzzer(frame_fuzzer
  SOURCES ${PROJECT_SOURCE_DIR}/server/conversions.cc ${PROJECT_SOURCE_DIR}/core/sensors/frame_validation.cc
          ${PROJECT_SOURCE_DIR}/core/mapping/static_map.cc ${PROJECT_SOURCE_DIR}/core/mapping/occupancy_grid.cc
          ${PROJECT_SOURCE_DIR}/core/sensors/beam_directions.cc ${PROJECT_SOURCE_DIR}/core/geometry/pose2.cc
  LIBS semap_proto)
semap_fuzzer(carmen_fuzzer
  SOURCES ${PROJECT_SOURCE_DIR}/robot-agent/replay/carmen_log.cc ${PROJECT_SOURCE_DIR}/core/geometry/pose2.cc
  LIBS ZLIB::ZLIB)
semap_fuzzer(world_fuzzer
  SOURCES ${PROJECT_SOURCE_DIR}/robot-agent/sim/world.cc ${PROJECT_SOURCE_DIR}/robot-agent/sim/catalogue.cc
          ${PROJECT_SOURCE_DIR}/robot-agent/sim/shape.cc ${PROJECT_SOURCE_DIR}/robot-agent/sim/segment_world.cc
          ${PROJECT_SOURCE_DIR}/core/geometry/pose2.cc
  LIBS semap_sim_proto)
target_compile_definitions(world_fuzzer PRIVATE SEMAP_WORLD_DIR="${PROJECT_SOURCE_DIR}/robot-agent/sim/worlds")
