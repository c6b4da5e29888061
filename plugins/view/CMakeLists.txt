# view: the live view of a running pipeline. view.window (OpenCV HighGUI, on its own GUI thread;
# Xlib to tell "no display" before HighGUI's Qt backend would abort) and view.web (Debian's
# cpp-httplib, found with pkg-config). The composition and the JPEG hand-over are a static library
# so that the tests call them directly.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # GLOBAL: the tests link it too
find_package(X11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs highgui)

add_library(visionpipe_view_lib STATIC compose.cpp latest_jpeg.cpp playback.cpp view_inputs.cpp)
target_include_directories(visionpipe_view_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_view_lib PUBLIC visionpipe::sdk opencv_core PRIVATE opencv_imgproc opencv_imgcodecs)
target_compile_options(visionpipe_view_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_view_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

visionpipe_add_plugin(view SOURCES window.cpp web.cpp plugin.cpp
                      LIBRARIES visionpipe_view_lib opencv_highgui PkgConfig::CPP_HTTPLIB X11::X11 nlohmann_json::nlohmann_json)
