# sim: synthetic scenes with exact ground truth (sim.scene, sim.dataset_writer), signals (sim.signal) and
# wheel odometry (sim.odometry).
# The renderer and scene code form a static library so that tests and the benchmark can use the
# classes directly; the plugin is that library plus the stages.
add_library(visionpipe_sim_lib STATIC
  camera_model.cpp scene_loader.cpp trajectory.cpp start_jitter.cpp renderer.cpp simulator.cpp dataset_format.cpp)
target_include_directories(visionpipe_sim_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_sim_lib PUBLIC visionpipe::sdk opencv_core yaml-cpp
                      PRIVATE opencv_imgcodecs nlohmann_json::nlohmann_json)
# Bit-identical frames on every machine: never fuse a*b+c into one FMA (results would depend on
# the target CPU's instruction set).
target_compile_options(visionpipe_sim_lib PRIVATE ${VISIONPIPE_WARNINGS} -ffp-contract=off)
set_target_properties(visionpipe_sim_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

visionpipe_add_plugin(sim SOURCES scene_stage.cpp dataset_writer.cpp signal_stage.cpp odometry_stage.cpp plugin.cpp
                      LIBRARIES visionpipe_sim_lib visionpipe::plugin_common opencv_imgcodecs
                                nlohmann_json::nlohmann_json)

# sim.detection_samples: the detection-sample generator is its own static library so that its tests
# and benchmark can call it directly; the stage joins the sim plugin.
add_library(visionpipe_detection_samples_lib STATIC detection_samples.cpp)
target_include_directories(visionpipe_detection_samples_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_detection_samples_lib PUBLIC visionpipe::sdk opencv_core)
target_compile_options(visionpipe_detection_samples_lib PRIVATE ${VISIONPIPE_WARNINGS} -ffp-contract=off)
set_target_properties(visionpipe_detection_samples_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
target_sources(visionpipe_plugin_sim PRIVATE detection_samples_stage.cpp)
target_link_libraries(visionpipe_plugin_sim PRIVATE visionpipe_detection_samples_lib)
