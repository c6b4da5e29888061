# sim.detection_samples: crops and frames per second of the detection-sample generator.
if(TARGET visionpipe_detection_samples_lib)
  add_executable(visionpipe_detection_samples_bench ${CMAKE_CURRENT_LIST_DIR}/detection_samples_bench.cpp)
  target_link_libraries(visionpipe_detection_samples_bench PRIVATE visionpipe_detection_samples_lib benchmark::benchmark)
  target_compile_options(visionpipe_detection_samples_bench PRIVATE ${VISIONPIPE_WARNINGS})
endif()
