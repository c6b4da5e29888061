# libFuzzer targets (clang; configured only with -DVISIONPIPE_FUZZ=ON, see README.md here).
# Each target reads one kind of file; its seed corpus is <target>/corpus/ (small inputs from the
# repository's own files plus every input that once crashed a reader: a regression corpus).
# CTest (label "fuzz") runs each for VISIONPIPE_FUZZ_SECONDS; new inputs go to the build folder,
# never into the committed corpus.
set(VISIONPIPE_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz test runs under CTest")
set(fuzz_work_dir "${PROJECT_BINARY_DIR}/fuzz")

add_custom_target(visionpipe_fuzzers)

# visionpipe_add_fuzzer(<name> SOURCES <files...> LIBRARIES <targets...>)
function(visionpipe_add_fuzzer name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;LIBRARIES")
  set(target ${name}_fuzz)
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE visionpipe::sdk ${ARG_LIBRARIES})
  target_compile_options(${target} PRIVATE ${VISIONPIPE_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(visionpipe_fuzzers ${target})
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/${name}/corpus")
  if(NOT IS_DIRECTORY "${corpus}")
    message(FATAL_ERROR "fuzz target ${name}: its seed corpus ${corpus} is missing")
  endif()
  # The first folder receives what the run discovers; the committed corpus is only read.
  file(MAKE_DIRECTORY ${fuzz_work_dir}/${name}/corpus ${fuzz_work_dir}/${name}/artifacts)
  add_test(NAME fuzz.${name}
           COMMAND $<TARGET_FILE:${target}> -max_total_time=${VISIONPIPE_FUZZ_SECONDS} -timeout=10
                   -rss_limit_mb=2048 -print_final_stats=1
                   -artifact_prefix=${fuzz_work_dir}/${name}/artifacts/
                   ${fuzz_work_dir}/${name}/corpus ${corpus})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

visionpipe_add_fuzzer(pipeline_loader SOURCES pipeline_loader_fuzz.cpp LIBRARIES visionpipe::core)
visionpipe_add_fuzzer(scene_loader SOURCES scene_loader_fuzz.cpp LIBRARIES visionpipe_sim_lib)
# The calibration reader (yaml-cpp, every layout it reads) and the PFM codec live in the plugins'
# shared library.
visionpipe_add_fuzzer(calibration_reader SOURCES calibration_reader_fuzz.cpp LIBRARIES visionpipe::plugin_common)
visionpipe_add_fuzzer(packet_decoder SOURCES packet_decoder_fuzz.cpp LIBRARIES visionpipe::core)
visionpipe_add_fuzzer(pfm_reader SOURCES pfm_reader_fuzz.cpp LIBRARIES visionpipe::plugin_common)
visionpipe_add_fuzzer(hogcn_model SOURCES hogcn_model_fuzz.cpp LIBRARIES visionpipe_hogcn_lib)
visionpipe_add_fuzzer(color_names SOURCES color_names_fuzz.cpp LIBRARIES visionpipe_color_names)
