# Features, model file and stages of the hogcn plugin (stages loaded through the harness; the
# feature library linked in to compare with dlib called directly).
# The Colour Names table (plugins/hogcn/color_names) has its own folder and builds without the plugin.
add_subdirectory(color_names)

if(NOT TARGET visionpipe_hogcn_lib)
  message(STATUS "tests/plugins/hogcn: the hogcn plugin is switched off; not built")
  return()
endif()
find_package(dlib REQUIRED)
visionpipe_add_test(plugin_hogcn_test SOURCES hogcn_test.cpp
                    LIBRARIES visionpipe_hogcn_lib dlib::dlib opencv_imgproc nlohmann_json::nlohmann_json)
add_dependencies(plugin_hogcn_test visionpipe_plugin_hogcn)
