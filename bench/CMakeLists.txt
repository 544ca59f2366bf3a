# Google Benchmark micro-benchmarks. Speed is measured here, never asserted in tests.
function(semap_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  semap_warnings(${name})
endfunction()

semap_bench(mapping_bench SOURCES mapping/occupancy_grid_bench.cc LIBS semap_core semap_sim)
semap_bench(storage_bench SOURCES storage/map_tile_bench.cc storage/learner_bench.cc
  LIBS semap_storage semap_sim semap_eval)
semap_bench(sim_bench SOURCES sim/simulator_bench.cc LIBS semap_sim)
semap_bench(perception_bench SOURCES perception/perception_bench.cc LIBS semap_core semap_sim)
semap_bench(recognition_bench SOURCES recognition/recognition_bench.cc LIBS semap_core semap_eval)
semap_bench(learning_bench SOURCES learning/learning_bench.cc LIBS semap_core semap_eval)
semap_bench(memory_bench SOURCES memory/object_memory_bench.cc LIBS semap_core semap_eval)
semap_bench(rgbd_bench SOURCES rgbd/rgbd_bench.cc LIBS semap_rgbd semap_sim)
semap_bench(pipeline_bench SOURCES pipeline/pipeline_bench.cc LIBS semap_core semap_eval)
target_compile_definitions(pipeline_bench PRIVATE SEMAP_DATA_DIR="${SEMAP_DATA_DIR}")

# Not a Google Benchmark: a load tool against a real server (docs/performance.md).
add_executable(semap-bench-ingest ingest/main.cc ingest/ingest_load.cc ingest/recorded_fleet.cc ingest/process_stats.cc)
target_link_libraries(semap-bench-ingest PRIVATE semap_client semap_agent_lib semap_sim semap_eval semap_flags)
semap_warnings(semap-bench-ingest)
