# The panoramic four-pair pipeline (pipelines/panoramic/pairs.yaml) at 640x480 per camera with
# SGBM, --threads 1 vs 2, on pre-rendered frames (panoramic_pairs_bench.cpp).
if(TARGET visionpipe_sim_lib)
  add_executable(visionpipe_panoramic_pairs_bench ${CMAKE_CURRENT_LIST_DIR}/panoramic_pairs_bench.cpp)
  target_link_libraries(visionpipe_panoramic_pairs_bench PRIVATE visionpipe::core visionpipe_sim_lib benchmark::benchmark)
  target_compile_options(visionpipe_panoramic_pairs_bench PRIVATE ${VISIONPIPE_WARNINGS})
  target_compile_definitions(visionpipe_panoramic_pairs_bench PRIVATE
    VISIONPIPE_PLUGIN_DIR="${VISIONPIPE_PLUGIN_OUTPUT_DIR}" VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(visionpipe_panoramic_pairs_bench visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_geometry visionpipe_plugin_eval)
endif()
