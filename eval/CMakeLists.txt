# `semap-eval`: the thesis's experiments reproduced on the simulator.
add_library(semap_eval STATIC
  recognition_dataset.cc
  described_runs.cc
  recognition_support.cc
  recognition_experiments.cc
  modality_experiment.cc
  experiment_output.cc
  clustering_simulation.cc
  clustering_experiments.cc
  live_small_things.cc
  live_truth.cc
  live_experiment.cc
  localisation_cases.cc
  localisation_experiment.cc
  server_child.cc
)
target_include_directories(semap_eval PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_eval PUBLIC semap_core semap_rgbd semap_sim semap_replay semap_client semap_agent_lib absl::strings absl::str_format_internal
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
semap_warnings(semap_eval)

add_executable(semap-eval eval_main.cc)
target_link_libraries(semap-eval PRIVATE semap_eval semap_flags)
# Where `localisation` looks for the real logs unless --data or $SEMAP_DATA_DIR says: the
# folder the build found (see the top CMakeLists.txt).
target_compile_definitions(semap-eval PRIVATE SEMAP_DEFAULT_DATA_DIR="${SEMAP_DATA_DIR}")
semap_warnings(semap-eval)
