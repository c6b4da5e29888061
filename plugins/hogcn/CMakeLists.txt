# hogcn: hogcn.train_svm and hogcn.detect_svm (HOG + Colour Names features, linear SVM). The
# features, the model file and the sliding-window scan are a static library so that the tests and
# the benchmark call them directly. HOG is dlib's extract_fhog_features (libdlib-dev); the Colour
# Names table is color_names/ (visionpipe_color_names).
find_package(dlib REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc ml)
add_subdirectory(color_names)

add_library(visionpipe_hogcn_lib STATIC features.cpp model.cpp detector.cpp train_stage.cpp detect_stage.cpp)
target_include_directories(visionpipe_hogcn_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_hogcn_lib
  PUBLIC visionpipe::sdk visionpipe_color_names opencv_core
  PRIVATE dlib::dlib Eigen3::Eigen opencv_imgproc opencv_ml nlohmann_json::nlohmann_json)
target_compile_options(visionpipe_hogcn_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_hogcn_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

visionpipe_add_plugin(hogcn SOURCES plugin.cpp LIBRARIES visionpipe_hogcn_lib)
