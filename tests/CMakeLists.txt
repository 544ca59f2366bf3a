include(GoogleTest)

# Helpers shared by tests: a temporary directory and a real semap-server process.
add_library(semap_test_support STATIC support/temp_dir.cc support/server_process.cc support/certificates.cc
  support/nginx_process.cc)
target_include_directories(semap_test_support PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_test_support PUBLIC GTest::gtest GTest::gmock absl::status absl::statusor)
target_compile_definitions(semap_test_support PRIVATE
  SEMAP_SERVER_BINARY="$<TARGET_FILE:semap-server>")
add_dependencies(semap_test_support semap-server)
semap_warnings(semap_test_support)

# One test binary per module, mirroring the source tree.
function(semap_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} semap_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SEMAP_CLI_BINARY="$<TARGET_FILE:semap>"
    SEMAP_ADMIN_BINARY="$<TARGET_FILE:semap-admin>"
    SEMAP_AGENT_BINARY="$<TARGET_FILE:semap-agent>"
    SEMAP_EVAL_BINARY="$<TARGET_FILE:semap-eval>"
    SEMAP_SERVER_BINARY_PATH="$<TARGET_FILE:semap-server>"
    SEMAP_DATA_DIR="${SEMAP_DATA_DIR}"
    SEMAP_PROTO_DIR="${PROJECT_SOURCE_DIR}/proto"
    SEMAP_TEST_FIXTURES="${PROJECT_SOURCE_DIR}/tests/fixtures")
  semap_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

semap_test(core_test
  SOURCES core/concurrency/work_pool_test.cc core/geometry/pose2_test.cc core/sensors/frame_validation_test.cc
          core/mapping/occupancy_grid_test.cc core/mapping/map_render_test.cc
          core/pipeline/site_pipeline_test.cc core/pipeline/site_pipeline_place_test.cc core/pipeline/rgbd_worker_test.cc core/pipeline/session_pruning_test.cc core/mapping/static_map_test.cc core/mapping/distance_field_test.cc
          core/perception/novelty_detector_test.cc core/perception/scan_segmenter_test.cc
          core/perception/footprint_test.cc core/perception/tracker_test.cc
          core/perception/own_motion_test.cc
          core/localisation/localiser_test.cc core/localisation/robot_pose_check_test.cc
          core/localisation/scan_matcher_test.cc
          core/description/laser_descriptors_test.cc
          core/recognition/graph_of_views_test.cc core/recognition/similarity_test.cc
          core/recognition/online_dictionary_test.cc core/learning/graph_clusterer_test.cc
          core/memory/object_memory_test.cc core/memory/object_index_test.cc core/memory/places_test.cc core/memory/object_queries_test.cc
          core/memory/absence_test.cc core/memory/object_learning_test.cc core/memory/join_policy_test.cc
          core/memory/people_counts_test.cc
          core/memory/look_suggestions_test.cc core/memory/questions_test.cc core/memory/refinement_test.cc core/memory/view_coverage_test.cc core/mapping/free_space_test.cc core/mapping/free_cells_test.cc
  LIBS semap_core semap_sim semap_replay semap_eval opencv_core opencv_imgcodecs)

semap_test(storage_test
  SOURCES storage/database_test.cc storage/site_repository_test.cc
          storage/map_tile_repository_test.cc storage/dictionary_repository_test.cc
          storage/learner_repository_test.cc storage/object_repository_test.cc
          storage/site_directory_test.cc storage/single_file_import_test.cc
  LIBS semap_storage semap_sim semap_eval SQLite::SQLite3)

semap_test(flags_test
  SOURCES flags/flag_set_test.cc
  LIBS semap_flags)

semap_test(server_test
  SOURCES server/server_options_test.cc server/site_registry_test.cc server/ingest_service_test.cc server/maps_service_test.cc
          server/object_conversions_test.cc
          server/stream_roster_test.cc
  LIBS semap_server_lib semap_sim semap_client semap_agent_lib)

semap_test(robot_agent_test
  SOURCES robot-agent/sim/sensors_test.cc robot-agent/sim/scenario_test.cc
          robot-agent/replay/carmen_log_test.cc robot-agent/replay/pcd_frames_test.cc
          robot-agent/real/stationary_people_test.cc robot-agent/kept_frames_test.cc
  LIBS semap_sim semap_replay semap_agent_lib semap_rgbd)

semap_test(e2e_test
  SOURCES e2e/map_round_trip_test.cc e2e/bad_input_test.cc e2e/cli_test.cc e2e/agent_test.cc e2e/perception_events_test.cc
          e2e/objects_test.cc e2e/security_test.cc e2e/crash_test.cc e2e/scale_out_test.cc
  LIBS semap_client semap_agent_lib semap_sim semap_server_lib opencv_core opencv_imgcodecs)
add_dependencies(e2e_test semap semap-agent semap-admin)

semap_test(client_test
  SOURCES client/address_test.cc
  LIBS semap_client)

semap_test(eval_test
  SOURCES eval/semap_eval_test.cc eval/live_truth_test.cc
  LIBS absl::status semap_eval)
add_dependencies(eval_test semap-eval semap-server)

semap_test(rgbd_test
  SOURCES core/rgbd/rgbd_segmenter_test.cc core/rgbd/rgbd_descriptors_test.cc core/rgbd/people_split_test.cc
          core/rgbd/pcd_file_test.cc core/rgbd/coloured_cloud_test.cc
  LIBS semap_rgbd semap_sim)
