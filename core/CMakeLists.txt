# The algorithms. Plain structs in, plain structs out: no gRPC, no Protobuf, no SQLite here.
add_library(semap_core STATIC
  concurrency/work_pool.cc
  geometry/pose2.cc
  sensors/frame_validation.cc
  sensors/scan_points.cc
  sensors/beam_directions.cc
  mapping/occupancy_grid.cc
  mapping/map_render.cc
  mapping/static_map.cc
  mapping/distance_field.cc
  mapping/free_space.cc
  mapping/free_cells.cc
  localisation/localiser.cc
  localisation/robot_pose_check.cc
  localisation/scan_matcher.cc
  perception/novelty_detector.cc
  perception/scan_segmenter.cc
  perception/tracker.cc
  perception/footprint.cc
  perception/own_motion.cc
  pipeline/site_pipeline.cc
  pipeline/rgbd_worker.cc
  pipeline/site_pipeline_place.cc
  pipeline/site_pipeline_rgbd.cc
  pipeline/stage_times.cc
  pipeline/session_pruning.cc
  description/descriptor.cc
  description/polyline.cc
  description/laser_descriptors.cc
  recognition/online_dictionary.cc
  recognition/graph_of_views.cc
  recognition/bag_of_views.cc
  recognition/view_filter.cc
  recognition/similarity.cc
  recognition/laser_vocabulary.cc
  recognition/rgbd_vocabulary.cc
  recognition/track_modeller.cc
  learning/merged_model.cc
  learning/cluster_memory.cc
  learning/classifier.cc
  learning/sequential_clusterer.cc
  learning/graph_clusterer.cc
  memory/absence.cc
  memory/label_check.cc
  memory/people_counts.cc
  memory/places.cc
  memory/object_index.cc
  memory/join_policy.cc
  memory/object_memory.cc
  memory/object_memory_invariants.cc
  memory/object_memory_refine.cc
  memory/refinement.cc
  memory/questions.cc
  memory/object_learning.cc
  memory/object_queries.cc
  memory/view_coverage.cc
  memory/look_suggestions.cc
)
target_include_directories(semap_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_core
  PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings absl::flat_hash_map
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs semap_rgbd Threads::Threads absl::flat_hash_set)
semap_warnings(semap_core)

# RGB-D segmentation and descriptors (thesis 3.3.2, 5.4.1). PCL stays inside these .cc
# files: their headers speak Eigen and plain structs, so nothing that includes them pays
# for PCL's headers.
add_library(semap_rgbd STATIC
  rgbd/coloured_cloud.cc
  rgbd/rgbd_segmenter.cc
  rgbd/rgbd_descriptors.cc
  rgbd/pcd_file.cc
  rgbd/rgbd_views.cc
  rgbd/people_split.cc
)
target_include_directories(semap_rgbd PUBLIC "${PROJECT_SOURCE_DIR}")
target_include_directories(semap_rgbd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(semap_rgbd PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(semap_rgbd
  PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings
  PRIVATE ${PCL_LIBRARIES})
semap_warnings(semap_rgbd)
