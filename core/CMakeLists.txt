# The core: parser, validator, plugin registry, executor (libvisionpipe), the test harness
# (libvisionpipe_testing) and the CLI.
file(GLOB VISIONPIPE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(visionpipe_core SHARED ${VISIONPIPE_CORE_SOURCES})
add_library(visionpipe::core ALIAS visionpipe_core)
set_target_properties(visionpipe_core PROPERTIES OUTPUT_NAME visionpipe EXPORT_NAME core
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(visionpipe_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(visionpipe_core
  PUBLIC visionpipe::sdk yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb spdlog::spdlog ${CMAKE_DL_LIBS} Threads::Threads opencv_core)
target_compile_options(visionpipe_core PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_core PRIVATE
  VISIONPIPE_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${VISIONPIPE_PLUGIN_INSTALL_DIR}"
  VISIONPIPE_RELATIVE_PLUGIN_DIR="${VISIONPIPE_PLUGIN_INSTALL_DIR}")

file(GLOB VISIONPIPE_TESTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/testing/*.cpp)
add_library(visionpipe_testing SHARED ${VISIONPIPE_TESTING_SOURCES})
add_library(visionpipe::testing ALIAS visionpipe_testing)
set_target_properties(visionpipe_testing PROPERTIES EXPORT_NAME testing
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(visionpipe_testing PUBLIC visionpipe::core PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(visionpipe_testing PRIVATE ${VISIONPIPE_WARNINGS})
# The harness searches the build tree's plugin folder first, so in-tree tests need no setup.
target_compile_definitions(visionpipe_testing PRIVATE
  VISIONPIPE_BUILD_PLUGIN_DIR="${VISIONPIPE_PLUGIN_OUTPUT_DIR}")

file(GLOB VISIONPIPE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(visionpipe ${VISIONPIPE_CLI_SOURCES})
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # `data verify`: SHA-256 of the data sets' files
target_link_libraries(visionpipe PRIVATE visionpipe::core CLI11::CLI11 spdlog::spdlog TBB::tbb OpenSSL::Crypto)
# `data` finds the source tree's share/datasets.yaml when it is not installed.
target_compile_definitions(visionpipe PRIVATE VISIONPIPE_SOURCE_SHARE_DIR="${PROJECT_SOURCE_DIR}/share")
target_compile_options(visionpipe PRIVATE ${VISIONPIPE_WARNINGS})

install(TARGETS visionpipe_core visionpipe_testing EXPORT visionpipeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS visionpipe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
