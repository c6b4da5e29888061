# The Debian package (cpack -G DEB), extracted with dpkg-deb and used from there: the demo
# pipeline, the example plugin built against it. One test, label `package`: cpack installs and
# compresses the whole tree (16-25 s; the test 40-60 s alone, 2-3 min in the suite on two cores);
# `ctest -LE package` leaves it out.
find_program(VISIONPIPE_DPKG_DEB dpkg-deb)
find_program(VISIONPIPE_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(VISIONPIPE_SANITIZE OR VISIONPIPE_FUZZ)
  # A package is made from a Release build; an instrumented one would need the sanitizer runtime
  # in every program that loads its libraries.
  message(STATUS "tests/install: sanitizer build; package test not built")
elseif(NOT (TARGET visionpipe_plugin_io AND TARGET visionpipe_plugin_image))
  message(STATUS "tests/install: the io or image plugin is switched off; package test not built")
elseif(NOT VISIONPIPE_DPKG_DEB OR NOT VISIONPIPE_DPKG_SHLIBDEPS)
  message(WARNING "tests/install: dpkg-deb or dpkg-shlibdeps not found (apt-get install dpkg-dev); "
                  "the package test is not run")
else()
  add_test(NAME package_deb_extracts_runs_and_builds_example
           COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${PROJECT_BINARY_DIR}/tests/package-scratch
                   -DVERSION=${PROJECT_VERSION} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                   -DMANDIR=${CMAKE_INSTALL_MANDIR} -DDATADIR=${CMAKE_INSTALL_DATADIR}
                   -DDOCDIR=${CMAKE_INSTALL_DOCDIR}
                   -DCONSUMER_DIR=${PROJECT_SOURCE_DIR}/tests/core/plugins/installed_consumer
                   -DINSTALL_TEST=${PROJECT_SOURCE_DIR}/tests/core/plugins/install_test.cmake
                   -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
  set_tests_properties(package_deb_extracts_runs_and_builds_example PROPERTIES TIMEOUT 900 LABELS package)
endif()

# `cmake --install` into a scratch prefix, then every installed pipeline validated by the installed
# binary: the files the pipelines name (scenes) must be installed where their relative paths lead.
if(NOT TARGET visionpipe_plugin_sim)
  message(STATUS "tests/install: the sim plugin is switched off; install test not built")
  return()
endif()
add_test(NAME install_pipelines_validate
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DPREFIX=${PROJECT_BINARY_DIR}/tests/install-scratch/prefix
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/validate_installed.cmake)
# Installing copies the plugins and the pipelines: seconds, but give a busy machine room.
set_tests_properties(install_pipelines_validate PROPERTIES TIMEOUT 600)
