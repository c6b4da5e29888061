# transport: packets between two processes over Cyclone DDS (the transport plugin's DDS link and
# the codecs, as transport.publish / transport.subscribe use them) beside a direct in-process edge
# of the executor: positions at 100 Hz, 640x480 images at 30 Hz (transport_bench.cpp).
if(TARGET visionpipe_transport_lib)
  add_executable(visionpipe_transport_bench ${CMAKE_CURRENT_LIST_DIR}/transport_bench.cpp)
  target_link_libraries(visionpipe_transport_bench PRIVATE visionpipe_transport_lib visionpipe::core
                        benchmark::benchmark visionpipe_test_support)
  target_compile_options(visionpipe_transport_bench PRIVATE ${VISIONPIPE_WARNINGS})
  target_compile_definitions(visionpipe_transport_bench PRIVATE VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
