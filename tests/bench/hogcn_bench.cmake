# HOG-CN features and detector (plugins/hogcn): per-window features, full-frame detection at
# 640x480 and 1280x720, dlib's fhog and OpenCV's HOGDescriptor::detectMultiScale for reference.
if(TARGET visionpipe_hogcn_lib)
  find_package(dlib REQUIRED)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc objdetect)
  add_executable(visionpipe_hogcn_bench hogcn_bench.cpp)
  target_link_libraries(visionpipe_hogcn_bench PRIVATE visionpipe_hogcn_lib benchmark::benchmark dlib::dlib
                        opencv_imgproc opencv_objdetect)
  target_compile_options(visionpipe_hogcn_bench PRIVATE ${VISIONPIPE_WARNINGS})
endif()
