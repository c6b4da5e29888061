# visionpipe::plugin_common: the code several plugins share (the stereo calibration file in the
# formats people have, read with yaml-cpp; one camera of a rig or scene file; EuRoC's camera sensor.yaml files and the stereo.geometry packet, the PFM codec, the disparity colour map,
# output file naming, PNG files written atomically, the seeds of per-frame random streams, image points undistorted by Newton steps). Not a plugin
# and not a family: a static, position-independent library with hidden symbols, linked privately by
# each plugin that needs it (each keeps its own hidden copy), so no plugin compiles or includes
# another plugin's files. Headers: <visionpipe/common/...>, namespace visionpipe::common.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(visionpipe_plugin_common STATIC
  src/calibration_file.cpp src/stereo_calibration.cpp src/pfm.cpp src/disparity_colormap.cpp src/file_naming.cpp
  src/euroc_calibration.cpp src/yaml_file.cpp src/camera_intrinsics.cpp src/png_file.cpp src/undistort_points.cpp)
add_library(visionpipe::plugin_common ALIAS visionpipe_plugin_common)
target_include_directories(visionpipe_plugin_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(visionpipe_plugin_common PUBLIC visionpipe::sdk opencv_core PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d yaml-cpp)
target_compile_options(visionpipe_plugin_common PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_plugin_common PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
