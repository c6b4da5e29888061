# cmake -DBINARY_DIR=<build> -DWORK_DIR=<scratch> -DVERSION=<x.y.z> -DLIBDIR=<lib> -DMANDIR=<share/man>
#       -DDATADIR=<share> -DDOCDIR=<share/doc/visionpipe> -DCONSUMER_DIR=<installed_consumer>
#       -DINSTALL_TEST=<install_test.cmake> -DGENERATOR=<cmake generator> -P package_test.cmake
#
# The Debian package as a user gets it: `cpack -G DEB` in the build folder, the control fields
# (Depends from dpkg-shlibdeps), then the .deb extracted with `dpkg-deb -x` into a scratch root
# (no root needed, and not /usr: the tree must work wherever it is). There the extracted binary
# runs the demo pipeline for a few frames with the extracted plugins and libvisionpipe only, and
# the example plugin shipped in the package is built against the extracted CMake package and
# loaded (install_test.cmake with INSTALLED_PREFIX).
foreach(var BINARY_DIR WORK_DIR VERSION LIBDIR MANDIR DATADIR DOCDIR CONSUMER_DIR INSTALL_TEST GENERATOR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "package_test.cmake: -D${var}=... is required")
  endif()
endforeach()

include("${CMAKE_CURRENT_LIST_DIR}/../support/run_step.cmake")

file(REMOVE_RECURSE "${WORK_DIR}")
string(TIMESTAMP started "%s")
run("cpack" "${CMAKE_CPACK_COMMAND}" -G DEB --config "${BINARY_DIR}/CPackConfig.cmake" -B "${WORK_DIR}/out")
string(TIMESTAMP finished "%s")
math(EXPR cpack_seconds "${finished} - ${started}")
file(GLOB debs "${WORK_DIR}/out/visionpipe_*.deb")
list(LENGTH debs deb_count)
if(NOT deb_count EQUAL 1)
  message(FATAL_ERROR "cpack made ${deb_count} visionpipe_*.deb files in ${WORK_DIR}/out, not one: ${debs}")
endif()
file(SIZE "${debs}" deb_bytes)
math(EXPR deb_kib "${deb_bytes} / 1024")
message(STATUS "cpack: ${debs} (${deb_kib} KiB) in ${cpack_seconds} s")

# The control fields. Depends must name what the binaries link (dpkg-shlibdeps), not be empty.
foreach(field Package Version Architecture Maintainer Section Depends)
  run("dpkg-deb -f ${field}" dpkg-deb -f "${debs}" ${field})
  string(STRIP "${last_output}" value)
  set(control_${field} "${value}")
  if(value STREQUAL "")
    message(FATAL_ERROR "the package has no ${field} field")
  endif()
endforeach()
if(NOT control_Package STREQUAL "visionpipe" OR NOT control_Version STREQUAL "${VERSION}")
  message(FATAL_ERROR "package ${control_Package} ${control_Version}, expected visionpipe ${VERSION}")
endif()
foreach(dependency libc6 libstdc\\+\\+6 libopencv-core libyaml-cpp libtbb)
  if(NOT control_Depends MATCHES "(^|, )${dependency}")
    message(FATAL_ERROR "Depends does not name ${dependency} (dpkg-shlibdeps): ${control_Depends}")
  endif()
endforeach()
message(STATUS "Depends: ${control_Depends}")

# Extracted elsewhere than /usr: every path below must come from this tree.
set(root "${WORK_DIR}/root")
run("dpkg-deb -x" dpkg-deb -x "${debs}" "${root}")
set(prefix "${root}/usr")
foreach(installed
    bin/visionpipe
    ${LIBDIR}/cmake/visionpipe/visionpipeConfig.cmake
    include/visionpipe/plugin.hpp
    include/visionpipe/core/registry.hpp
    ${DATADIR}/visionpipe/pipelines/demo/video-edges.yaml
    ${DATADIR}/visionpipe/share/scenes/static_target.yaml
    ${DATADIR}/visionpipe/share/rigs/panoramic.yaml
    ${DATADIR}/bash-completion/completions/visionpipe
    ${MANDIR}/man1/visionpipe.1.gz
    ${MANDIR}/man1/visionpipe-run.1.gz
    ${DOCDIR}/examples/hello-plugin/CMakeLists.txt)
  if(NOT EXISTS "${prefix}/${installed}")
    message(FATAL_ERROR "the package has no /usr/${installed}")
  endif()
endforeach()
file(GLOB plugins "${prefix}/${LIBDIR}/visionpipe/plugins/visionpipe-*.so")
list(LENGTH plugins plugin_count)
if(plugin_count LESS 5)
  message(FATAL_ERROR "the package has ${plugin_count} plugins in /usr/${LIBDIR}/visionpipe/plugins")
endif()

set(vp "${prefix}/bin/visionpipe")
# Only what the package holds: no plugin folder from the environment.
set(clean_env "${CMAKE_COMMAND}" -E env --unset=VISIONPIPE_PLUGIN_PATH)
run("ldd" ldd "${vp}")
if(NOT last_output MATCHES "libvisionpipe\\.so[.0-9]* => ([^ \n]+)")
  message(FATAL_ERROR "ldd does not resolve libvisionpipe for ${vp}:\n${last_output}")
endif()
file(REAL_PATH "${CMAKE_MATCH_1}" libvisionpipe)
file(REAL_PATH "${root}" real_root)
string(FIND "${libvisionpipe}" "${real_root}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "the extracted binary loads ${libvisionpipe}, not the package's libvisionpipe")
endif()
run("plugins" ${clean_env} "${vp}" plugins --format json)
string(JSON loaded LENGTH "${last_output}" plugins)
string(JSON errors LENGTH "${last_output}" errors)
if(NOT loaded EQUAL plugin_count OR NOT errors EQUAL 0)
  message(FATAL_ERROR "the extracted binary loaded ${loaded} of the ${plugin_count} packaged plugins, "
                      "${errors} load errors:\n${last_output}")
endif()
math(EXPR last "${loaded} - 1")
foreach(i RANGE ${last})
  string(JSON file GET "${last_output}" plugins ${i} file)
  string(FIND "${file}" "${real_root}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "the extracted binary loaded a plugin from outside the package: ${file}")
  endif()
endforeach()
message(STATUS "the extracted binary: libvisionpipe and ${loaded} plugins from ${root}")

# The demo pipeline (OpenCV's Megamind.avi from opencv-doc), five frames.
set(frames 5)
run("run the demo pipeline" ${clean_env} "${vp}" run "${prefix}/${DATADIR}/visionpipe/pipelines/demo/video-edges.yaml"
    --frames ${frames} --output "${WORK_DIR}/demo")
file(STRINGS "${WORK_DIR}/demo/frame_metrics.csv" rows)
list(LENGTH rows row_count)
math(EXPR expected_rows "${frames} + 1")  # a header, then a row per frame
if(NOT row_count EQUAL expected_rows)
  message(FATAL_ERROR "the demo wrote ${row_count} lines of frame_metrics.csv, expected ${expected_rows}")
endif()
if(NOT EXISTS "${WORK_DIR}/demo/edges/edges_000000.png")
  message(FATAL_ERROR "the demo wrote no edge map (${WORK_DIR}/demo/edges/edges_000000.png)")
endif()
message(STATUS "demo pipeline: ${frames} frames")

# The example plugin the package ships, built against the extracted CMake package and loaded.
run("example plugin against the package" "${CMAKE_COMMAND}"
    -DINSTALLED_PREFIX=${prefix} -DWORK_DIR=${WORK_DIR}/example
    -DEXAMPLE_DIR=${prefix}/${DOCDIR}/examples/hello-plugin -DCONSUMER_DIR=${CONSUMER_DIR}
    -DGENERATOR=${GENERATOR} -P "${INSTALL_TEST}")
message(STATUS "example plugin: built against the package and loaded\n${last_output}")
file(REMOVE_RECURSE "${WORK_DIR}")
