// Packet types shared by the stereo stages and by the plugins that consume their outputs
// (triangulation, ROI stages). Header-only; include it as "stereo/stereo_geometry.hpp" from a plugin
// under plugins/ (add ${PROJECT_SOURCE_DIR}/plugins to the include path) or by relative path.
//
// Two types:
//   stereo.geometry  StereoGeometry (from stereo.rectify or geometry.stereo_calibration): what is
//                    known about the pair after rectification —
//                    rectified projection matrices P1 P2, the disparity-to-depth matrix Q, baseline,
//                    focal length, principal points — plus the original calibration (K, D, R, T) for
//                    triangulation on unrectified images. Emitted once per frame (the same shared
//                    value every frame, so it costs one shared_ptr copy).
//   stereo.roi       Roi: one integer rectangle in one camera's image. The ROI input of the matchers
//                    (stereo.bm, stereo.sgbm, stereo.gc) takes a stereo.roi in LEFT image
//                    coordinates. detect.roi makes one; detect.hough_circle searches inside one and
//                    geometry.triangulate_pixel_offset adds its top-left corner back. Decision (agreed for issue 4): a dedicated type rather than a
//                    Detections packet with one box, because a matcher needs exactly one integer
//                    rectangle and "which box of several?" must not be a frame-time question.
//                    An empty rectangle means "no target this frame": the matcher then emits a
//                    full-size disparity map with every pixel invalid, without matching anything.
//                    No packet at all (input not connected, or the producer emitted nothing this
//                    frame) means "match the whole image", so a ROI producer should emit an empty
//                    Roi when it finds nothing rather than skip the frame.
//                    The rectangle is clipped to the image; a rectangle entirely outside is empty.
//
// Registration: the registry knows a packet type only if some loaded plugin registered it, and
// plugins load in an unspecified order, so EVERY plugin whose ports use one of these types calls
// visionpipe::stereo::add_packet_types(registrar) in its VISIONPIPE_PLUGIN block. Registering the
// same name with the same doc from several plugins is allowed (registry.cpp checks the doc matches),
// which is why the docs live here, once.
//
// Units follow types.hpp: lengths in metres (T, baseline, Q's translation part), pixels for
// image quantities. Conventions: x_right = x_left - d (d = disparity > 0 for points in front);
// rectified frames have the origin at the left rectified camera centre, x right, y down, z forward.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::stereo {

struct StereoGeometry {
  // --- rectified pair (what stereo.rectify outputs images for) --------------------------------
  cv::Matx34d P1 = cv::Matx34d::zeros();  // left rectified projection [f 0 cx1 0; 0 f cy 0; 0 0 1 0]
  cv::Matx34d P2 = cv::Matx34d::zeros();  // right rectified projection, P2(0,3) = -f * baseline_m
  cv::Matx44d Q = cv::Matx44d::zeros();   // [x y d 1] -> homogeneous [X Y Z W] (cv::reprojectImageTo3D)
  cv::Matx33d R1 = cv::Matx33d::eye();    // rotation original left camera -> rectified left
  cv::Matx33d R2 = cv::Matx33d::eye();    // rotation original right camera -> rectified right
  double baseline_m = 0.0;                // distance between the camera centres, metres (> 0)
  double focal_px = 0.0;                  // rectified focal length P1(0,0) (= P1(1,1)), pixels
  cv::Point2d principal_left;             // (cx1, cy) of P1, pixels
  cv::Point2d principal_right;            // (cx2, cy) of P2, pixels; cx2 != cx1 only without ZERO_DISPARITY
  cv::Size image_size;                    // size of the rectified images, pixels
  cv::Rect valid_roi_left, valid_roi_right;  // all-valid-pixel rectangles from cv::stereoRectify

  // --- original calibration (unrectified cameras) ---------------------------------------------
  cv::Matx33d K1 = cv::Matx33d::eye(), K2 = cv::Matx33d::eye();  // intrinsics, pixels
  std::vector<double> D1, D2;             // distortion k1 k2 p1 p2 k3 [k4 k5 k6 ...] as OpenCV orders them
  cv::Matx33d R = cv::Matx33d::eye();     // p_right = R * p_left + T (OpenCV stereoCalibrate convention)
  cv::Vec3d T{0, 0, 0};                   // metres
  cv::Size calibration_image_size;        // image size the calibration was made for

  // --- names ----------------------------------------------------------------------------------
  std::string left_camera = "left", right_camera = "right";
  std::string frame = "left_rectified";   // coordinate frame of points triangulated from P1/P2/Q

  // Depth (metres) of a point with disparity d pixels on the rectified pair: Z = f * B / d, valid
  // for d > 0 when both principal points coincide (the default, CALIB_ZERO_DISPARITY); in general
  // use Q, which accounts for cx1 != cx2.
  cv::Point3d reproject(double x, double y, double d) const {
    const cv::Vec4d h = Q * cv::Vec4d(x, y, d, 1.0);
    return {h[0] / h[3], h[1] / h[3], h[2] / h[3]};
  }
};

// A rectangle in one camera's image (see the top of this file for the matchers' contract).
struct Roi {
  cv::Rect rect;          // pixels; empty (width or height 0) = no region this frame
  std::string camera;     // camera whose image the rectangle is in, e.g. "left"
};

inline constexpr const char* kGeometryDoc =
    "stereo geometry after rectification: P1, P2, Q, baseline (m), focal (px) and the original K D R T";
inline constexpr const char* kRoiDoc =
    "one integer rectangle in one camera's image (empty = no region this frame)";

}  // namespace visionpipe::stereo

VISIONPIPE_PACKET_TYPE(visionpipe::stereo::StereoGeometry, "stereo.geometry",
                       visionpipe::stereo::kGeometryDoc);
VISIONPIPE_PACKET_TYPE(visionpipe::stereo::Roi, "stereo.roi", visionpipe::stereo::kRoiDoc);

namespace visionpipe::stereo {

// Call from every plugin whose ports use stereo.geometry or stereo.roi (see above).
inline void add_packet_types(Registrar& registrar) {
  registrar.add_packet_type<StereoGeometry>();
  registrar.add_packet_type<Roi>();
}

}  // namespace visionpipe::stereo
