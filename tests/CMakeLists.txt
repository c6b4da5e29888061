find_package(GTest REQUIRED)
include(GoogleTest)

# Sanitizer builds: the tests' own code (mostly GoogleTest templates) at -O0 and without fuzzing
# coverage, which takes about 40 % off its compile time; what they test (core, plugins) keeps
# -O1 and every instrumentation, and the tests' code still has ASan + UBSan.
if(VISIONPIPE_SANITIZE OR VISIONPIPE_FUZZ)
  add_compile_options(-O0)
  if(VISIONPIPE_FUZZ)
    add_compile_options(-fno-sanitize=fuzzer-no-link)
  endif()
endif()

# visionpipe_add_test(<name> SOURCES <files...> [LIBRARIES <targets...>] [TIMEOUT <seconds>])
# A GoogleTest executable registered with CTest; the tests run from the source tree's root so that
# pipelines/ and share/ resolve, and see the build's plugin folder. TIMEOUT: each test's limit.
function(visionpipe_add_test name)
  # LABELS: ctest labels of every test the binary holds (sanitizer_skip: .ci/sanitize leaves them
  # out; README, Testing names each such binary and why).
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "TIMEOUT" "SOURCES;LIBRARIES;LABELS")
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE visionpipe::testing GTest::gtest_main GTest::gmock ${ARG_LIBRARIES})
  target_compile_options(${name} PRIVATE ${VISIONPIPE_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VISIONPIPE_BINARY_DIR="${PROJECT_BINARY_DIR}"
    VISIONPIPE_CLI="$<TARGET_FILE:visionpipe>"
    VISIONPIPE_PLUGIN_DIR="${VISIONPIPE_PLUGIN_OUTPUT_DIR}")
  set(properties "")
  if(ARG_TIMEOUT)
    list(APPEND properties TIMEOUT ${ARG_TIMEOUT})
  endif()
  if(ARG_LABELS)
    list(JOIN ARG_LABELS ";" labels)
    list(APPEND properties LABELS "${labels}")
  endif()
  if(properties)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

file(GLOB test_subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT test_subdirs)
foreach(dir IN LISTS test_subdirs)
  # fuzz/: its own clang build (-DVISIONPIPE_FUZZ=ON, added from the top level).
  if(NOT dir STREQUAL "fuzz" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
