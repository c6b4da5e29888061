# cmake -DBUILD_DIR=<visionpipe build> -DWORK_DIR=<scratch> -DEXAMPLE_DIR=<share/examples/hello-plugin>
#       -DCONSUMER_DIR=<installed_consumer> -DGENERATOR=<cmake generator>
#       [-DCXX_COMPILER=<compiler> -DSANITIZER_FLAGS=<flags>] [-DINSTALLED_PREFIX=<prefix>]
#       -P install_test.cmake
#
# Installs the build to a scratch prefix, builds the example plugin project and a test program
# against that prefix only, then loads the plugin with the installed libvisionpipe (and with the
# installed CLI's `visionpipe plugins`, once the CLI has that command). With INSTALLED_PREFIX
# (the package test: a .deb extracted there), that prefix is checked instead and BUILD_DIR unused.
set(required_vars WORK_DIR EXAMPLE_DIR CONSUMER_DIR GENERATOR)
if(NOT DEFINED INSTALLED_PREFIX)
  list(APPEND required_vars BUILD_DIR)
endif()
foreach(var IN LISTS required_vars)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake: -D${var}=... is required")
  endif()
endforeach()

include("${CMAKE_CURRENT_LIST_DIR}/../../support/run_step.cmake")

file(REMOVE_RECURSE "${WORK_DIR}")
if(DEFINED INSTALLED_PREFIX)
  set(prefix "${INSTALLED_PREFIX}")
else()
  set(prefix "${WORK_DIR}/prefix")
  run("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
endif()
foreach(installed
    "${prefix}/lib/cmake/visionpipe/visionpipeConfig.cmake"
    "${prefix}/lib/cmake/visionpipe/visionpipe-plugin.cmake"
    "${prefix}/include/visionpipe/plugin.hpp"
    "${prefix}/include/visionpipe/core/registry.hpp"
    "${prefix}/bin/visionpipe")
  if(NOT EXISTS "${installed}")
    message(FATAL_ERROR "the install did not produce ${installed}")
  endif()
endforeach()
file(GLOB test_plugins "${prefix}/lib/visionpipe/plugins/visionpipe-test_*")
if(test_plugins)
  message(FATAL_ERROR "test fixture plugins were installed: ${test_plugins}")
endif()

# Only the scratch prefix: the projects must not see the build tree.
set(configure_args -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(DEFINED SANITIZER_FLAGS)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_CXX_FLAGS=${SANITIZER_FLAGS}"
       "-DCMAKE_EXE_LINKER_FLAGS=${SANITIZER_FLAGS}" "-DCMAKE_MODULE_LINKER_FLAGS=${SANITIZER_FLAGS}")
endif()
run("configure example" "${CMAKE_COMMAND}" -S "${EXAMPLE_DIR}" -B "${WORK_DIR}/hello-build" ${configure_args})
run("build example" "${CMAKE_COMMAND}" --build "${WORK_DIR}/hello-build" --parallel 2)
set(plugin_dir "${WORK_DIR}/hello-build/plugins")
if(NOT EXISTS "${plugin_dir}/visionpipe-hello.so")
  message(FATAL_ERROR "the example did not produce ${plugin_dir}/visionpipe-hello.so")
endif()
run("install example" "${CMAKE_COMMAND}" --install "${WORK_DIR}/hello-build" --prefix "${WORK_DIR}/hello-prefix")
if(NOT EXISTS "${WORK_DIR}/hello-prefix/lib/visionpipe/plugins/visionpipe-hello.so")
  message(FATAL_ERROR "installing the example did not put visionpipe-hello.so in lib/visionpipe/plugins")
endif()

run("configure consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_DIR}" -B "${WORK_DIR}/consumer-build" ${configure_args})
run("build consumer" "${CMAKE_COMMAND}" --build "${WORK_DIR}/consumer-build" --parallel 2)
run("load example with the installed libvisionpipe"
    "${CMAKE_COMMAND}" -E env "VP_EXAMPLE_PLUGIN_DIR=${plugin_dir}"
    "${WORK_DIR}/consumer-build/load_example_test")

# The installed CLI, as a user would check the plugin. Until the CLI has a `plugins` command
# (`visionpipe plugins --help` fails), this step is reported as skipped, not passed.
execute_process(COMMAND "${prefix}/bin/visionpipe" plugins --help
                RESULT_VARIABLE help_rc OUTPUT_QUIET ERROR_QUIET)
if(help_rc EQUAL 0)
  run("installed visionpipe plugins" "${prefix}/bin/visionpipe" plugins --plugin-path "${plugin_dir}")
  if(NOT last_output MATCHES "hello\\.invert")
    message(FATAL_ERROR "`visionpipe plugins --plugin-path ${plugin_dir}` does not list hello.invert:\n${last_output}")
  endif()
else()
  message(STATUS "installed visionpipe plugins: SKIPPED (the CLI has no `plugins` command yet)")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
