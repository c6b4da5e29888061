# fusion: fusion.multi_view (several views' measurements of a target, gated, fused by covariance,
# tracked by a constant-velocity Kalman filter).
find_package(OpenCV 4 REQUIRED COMPONENTS core)
visionpipe_add_plugin(fusion SOURCES multi_view.cpp plugin.cpp LIBRARIES visionpipe::plugin_common opencv_core)
