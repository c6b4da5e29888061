# Plugin loading: a good test plugin and deliberately broken ones, each built into its own folder
# under fixtures/ (never into the real plugin folder, never installed), plus the installed-package
# test that builds share/examples/hello-plugin out of tree.
set(fixture_root "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
set(fixture_targets "")

# visionpipe_add_test_plugin(<case> <source> [LIBRARIES ...]): fixtures/<case>/visionpipe-<case>.so
function(visionpipe_add_test_plugin case source)
  visionpipe_add_plugin(test_${case} SOURCES fixtures/${source} ${ARGN}
                        OUTPUT_DIRECTORY "${fixture_root}/${case}" NO_INSTALL)
  target_include_directories(visionpipe_plugin_test_${case} PRIVATE fixtures)
  set(fixture_targets ${fixture_targets} visionpipe_plugin_test_${case} PARENT_SCOPE)
endfunction()

visionpipe_add_test_plugin(good good_plugin.cpp)
visionpipe_add_test_plugin(no_entry no_entry.cpp)
visionpipe_add_test_plugin(api_999 api_999.cpp)
visionpipe_add_test_plugin(duplicate duplicate_stage.cpp)
visionpipe_add_test_plugin(throws throws_on_register.cpp)
visionpipe_add_test_plugin(bad_types bad_types.cpp)
visionpipe_add_test_plugin(bad_metrics bad_metrics.cpp)

# The helper lives in a folder of its own, and the plugin gets no build run path: the loader
# cannot find libvp_test_missing_helper.so, exactly like a dependency that was never installed.
add_library(vp_test_missing_helper SHARED fixtures/missing_helper.cpp)
set_target_properties(vp_test_missing_helper PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/helper-not-on-any-path")
visionpipe_add_test_plugin(needs_helper needs_helper.cpp LIBRARIES vp_test_missing_helper)
set_target_properties(visionpipe_plugin_test_needs_helper PROPERTIES SKIP_BUILD_RPATH ON)

# A ".so" that is a text file, plus things a folder scan must ignore: another file type, and a
# sub-folder (scans are not recursive).
file(WRITE "${fixture_root}/not_a_library/visionpipe-not_a_library.so"
     "This is a text file with a .so name; the dynamic loader must refuse it as not an ELF file.\n")
file(WRITE "${fixture_root}/not_a_library/README.txt" "not a plugin, not a .so: ignored\n")
file(WRITE "${fixture_root}/not_a_library/nested/visionpipe-nested.so" "never looked at\n")

visionpipe_add_test(registry_test SOURCES registry_test.cpp LIBRARIES visionpipe_test_support)
target_include_directories(registry_test PRIVATE fixtures)
target_link_libraries(registry_test PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(registry_test PRIVATE VP_TEST_FIXTURE_DIR="${fixture_root}")
add_dependencies(registry_test ${fixture_targets})

# The installed package: install this build to a scratch prefix, build share/examples/hello-plugin
# and a small test program against it, and load the example with the installed libvisionpipe.
# A sanitizer build's libvisionpipe needs the sanitizer runtime in the program that loads it, so
# the two projects are then built with this build's compiler and sanitizer flags.
set(install_test_sanitizer_args)
if(VISIONPIPE_SANITIZE OR VISIONPIPE_FUZZ)
  string(JOIN " " sanitizer_flags ${VISIONPIPE_SANITIZER_FLAGS})
  set(install_test_sanitizer_args "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DSANITIZER_FLAGS=${sanitizer_flags}")
endif()
add_test(NAME installed_package_builds_and_loads_example_plugin
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
                 -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/share/examples/hello-plugin
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/installed_consumer
                 -DGENERATOR=${CMAKE_GENERATOR}
                 ${install_test_sanitizer_args}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(installed_package_builds_and_loads_example_plugin PROPERTIES TIMEOUT 180)
