cmake_minimum_required(VERSION 3.25)
project(visionpipe VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Vision pipelines as YAML graphs of plugin stages")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VISIONPIPE_BUILD_TESTS "Build the tests" ON)
option(VISIONPIPE_BUILD_BENCHMARKS "Build the benchmarks" ON)

include(GNUInstallDirs)
# The build tree mirrors the install layout, so the CLI finds plugins at <exe>/../lib/visionpipe/plugins
# in both.
set(VISIONPIPE_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/visionpipe/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(VISIONPIPE_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/${VISIONPIPE_PLUGIN_INSTALL_DIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

set(VISIONPIPE_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# -DVISIONPIPE_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on every target (core, CLI,
# plugins, tests), so the runtime sits in each executable and the dlopen'ed plugins carry the same
# instrumentation. Use its own build folder (build-asan). Suppressions: share/sanitizers/.
option(VISIONPIPE_SANITIZE "Build everything with ASan + UBSan" OFF)
# -DVISIONPIPE_FUZZ=ON (clang only): the libFuzzer targets in tests/fuzz, with the code they reach
# instrumented for coverage, ASan and UBSan. Own build folder (build-fuzz); see tests/fuzz/README.md.
option(VISIONPIPE_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(VISIONPIPE_SANITIZE OR VISIONPIPE_FUZZ)
  # An undefined-behaviour report is an error (non-zero exit), not a line in a log nobody reads.
  # -g1: file and line in the reports' stacks, at a fraction of full debug info's build time.
  set(VISIONPIPE_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                                 -fno-omit-frame-pointer -g1)
  add_compile_options(${VISIONPIPE_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  # Lets the core keep plugins mapped until exit (registry.cpp), so leak reports have symbols.
  add_compile_definitions(VISIONPIPE_SANITIZE)
endif()
if(VISIONPIPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VISIONPIPE_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# --- SDK: header-only; the only thing a plugin links ------------------------------------------
add_library(visionpipe_sdk INTERFACE)
add_library(visionpipe::sdk ALIAS visionpipe_sdk)
set_target_properties(visionpipe_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(visionpipe_sdk INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(visionpipe_sdk INTERFACE opencv_core Boost::headers)
# Boost.DLL on std::filesystem: no boost_filesystem library needed.
target_compile_definitions(visionpipe_sdk INTERFACE BOOST_DLL_USE_STD_FS)
target_compile_features(visionpipe_sdk INTERFACE cxx_std_20)

include(share/cmake/visionpipe-plugin.cmake)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(docs)

if(VISIONPIPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VISIONPIPE_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# --- install + package config -----------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/visionpipe DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY core/include/visionpipe DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS visionpipe_sdk EXPORT visionpipeTargets)
# Created even when every plugin family is switched off: visionpipeConfig.cmake checks it exists.
install(DIRECTORY DESTINATION ${VISIONPIPE_PLUGIN_INSTALL_DIR})
install(EXPORT visionpipeTargets NAMESPACE visionpipe::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/visionpipe)
configure_package_config_file(share/cmake/visionpipeConfig.cmake.in
  "${PROJECT_BINARY_DIR}/visionpipeConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/visionpipe
  PATH_VARS VISIONPIPE_PLUGIN_INSTALL_DIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/visionpipeConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/visionpipeConfig.cmake"
              "${PROJECT_BINARY_DIR}/visionpipeConfigVersion.cmake"
              share/cmake/visionpipe-plugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/visionpipe)
install(DIRECTORY pipelines DESTINATION ${CMAKE_INSTALL_DATADIR}/visionpipe USE_SOURCE_PERMISSIONS)
# The pipelines name their scenes (and templates) as ../../share/scenes/...: installed at the same place relative
# to them, so that the installed pipelines validate and run as they do in the source tree.
install(DIRECTORY share/scenes share/rigs share/templates share/depth share/models share/transport share/datasets share/training DESTINATION ${CMAKE_INSTALL_DATADIR}/visionpipe/share)
# The data set catalogue (`visionpipe data`), beside its checksum lists.
install(FILES share/datasets.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/visionpipe/share)
# Where bash-completion looks for a command's completion (loaded on first TAB).
install(FILES share/bash-completion/completions/visionpipe
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
install(DIRECTORY share/examples/hello-plugin DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# --- Debian package: `cpack -G DEB` in the build folder -> visionpipe_<version>_<arch>.deb -------
# Everything `cmake --install` installs, under /usr. Depends comes from the libraries the binaries
# really link (dpkg-shlibdeps); what only plugin authors need (the -dev packages find_package
# (visionpipe) looks for) is suggested. tests/install/package_test.cmake builds and checks it.
set(VISIONPIPE_PACKAGE_MAINTAINER "visionpipe maintainers <maintainers@users.noreply.visionpipe.example>"
    CACHE STRING "Maintainer field of the Debian package")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME visionpipe)
set(CPACK_PACKAGE_VENDOR visionpipe)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${VISIONPIPE_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The extended description; CPack puts the summary above it as the synopsis.
string(CONCAT CPACK_DEBIAN_PACKAGE_DESCRIPTION
  "A pipeline is a graph of stages written in YAML. Stages live in plugins, each\n"
  "declaring typed ports and a parameter schema that the core checks before a run.\n"
  "The visionpipe command validates, runs, compares, sweeps and draws pipelines.\n"
  "Ships the plugins, the pipelines with their scenes and rigs, man pages, bash\n"
  "completion, and the plugin SDK (headers, CMake package, an example plugin).")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# A shlibs file for the two libraries, and ldconfig run by dpkg's trigger (as lintian asks; CPack's
# own postinst/postrm call it as well). Written here: CPack's GENERATE_SHLIBS warns for every
# plugin, a module without a soname.
string(CONCAT shlibs "libvisionpipe ${PROJECT_VERSION_MAJOR} visionpipe (>= ${PROJECT_VERSION})\n"
                     "libvisionpipe_testing ${PROJECT_VERSION_MAJOR} visionpipe (>= ${PROJECT_VERSION})\n")
file(CONFIGURE OUTPUT "${PROJECT_BINARY_DIR}/debian/shlibs" CONTENT "${shlibs}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${PROJECT_BINARY_DIR}/debian/shlibs"
                                       "${PROJECT_SOURCE_DIR}/share/debian/triggers")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "bash-completion, opencv-doc, graphviz, gnuplot-nox")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "cmake, g++, libopencv-dev, libboost-dev, libyaml-cpp-dev, nlohmann-json3-dev, libtbb-dev")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
