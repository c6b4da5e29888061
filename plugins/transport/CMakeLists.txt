# transport: pipelines in several processes. transport.publish / transport.subscribe move packets
# of any type with a codec over Eclipse Cyclone DDS (C API, Debian's cyclonedds-dev), one opaque
# bytes topic type (packet_sample.idl) compiled by idlc (cyclonedds-tools) at build time. The DDS
# side is a static library so that the tests and the benchmark can use it directly.
find_package(CycloneDDS REQUIRED)
enable_language(C)
if(VISIONPIPE_FUZZ AND NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VISIONPIPE_FUZZ needs clang for C too (idlc's generated C gets the libFuzzer "
                      "flags): -DCMAKE_C_COMPILER=clang")
endif()
idlc_generate(TARGET visionpipe_transport_idl FILES packet_sample.idl)

add_library(visionpipe_transport_lib STATIC dds_link.cpp)
target_include_directories(visionpipe_transport_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_transport_lib PUBLIC visionpipe::sdk CycloneDDS::ddsc
                      PRIVATE visionpipe_transport_idl)
target_compile_options(visionpipe_transport_lib PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${VISIONPIPE_WARNINGS}>)
set_target_properties(visionpipe_transport_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden C_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

visionpipe_add_plugin(transport SOURCES publish.cpp subscribe.cpp qos_params.cpp plugin.cpp
                      LIBRARIES visionpipe_transport_lib)
