// visionpipe SDK: packet types of stereo geometry, which several plugins exchange (the stereo
// matchers, the triangulators, the ROI and detection stages, the writers). Registered by the core
// with the types of types.hpp, so no plugin registers them. Kept out of types.hpp so that a plugin
// that does not use them does not depend on them. Conventions as in types.hpp: lengths in metres,
// pixels for image quantities.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "visionpipe/codec.hpp"
#include "visionpipe/packet.hpp"

namespace visionpipe {

// The lens model of a calibrated camera, as OpenCV names the two families:
//   kPinhole  Brown-Conrady: r_d = r (1 + k1 r^2 + k2 r^4 + k3 r^6 ...) + tangential terms, with
//             r = tan(angle off axis); distortion k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]]
//             (cv::undistortPoints, cv::stereoRectify);
//   kFisheye  equidistant (Kannala-Brandt): r_d = theta (1 + k1 theta^2 + ... + k4 theta^8) with
//             theta the angle off axis; distortion exactly k1 k2 k3 k4 (cv::fisheye::*).
// A wide-angle lens (130 deg and more) is a fisheye: tan(theta) diverges at 90 deg, so a polynomial
// in r cannot follow its image radius towards the rim.
enum class LensModel : std::uint8_t { kPinhole = 0, kFisheye = 1 };

inline const char* lens_model_name(LensModel lens) { return lens == LensModel::kFisheye ? "fisheye" : "pinhole"; }

// What a stereo pair's calibration says after rectification (stereo.rectify and
// geometry.stereo_calibration emit it; the matchers' users and the triangulators read it): the
// rectified projection matrices P1 P2, the disparity-to-depth matrix Q, baseline, focal length,
// principal points, plus the original calibration (K, D, R, T) for triangulation on unrectified
// images. Sent every frame as the same shared value (one shared_ptr copy).
// Conventions: x_right = x_left - d (d > 0 for points in front); rectified frames have the origin
// at the left rectified camera centre, x right, y down, z forward.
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
                                          // (pinhole), or k1 k2 k3 k4 (fisheye)
  LensModel lens = LensModel::kPinhole;   // both cameras' lens model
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

// One integer rectangle in one camera's image. The ROI input of the matchers (stereo.bm,
// stereo.sgbm, stereo.gc) takes one in LEFT image coordinates: a dedicated type rather than
// a Detections packet with one box, because a matcher needs exactly one integer rectangle and
// "which box of several?" must not be a frame-time question. An empty rectangle means "no target
// this frame" (the matcher emits a full-size map with every pixel invalid); no packet at all means
// "the whole image", so a ROI producer emits an empty Roi when it finds nothing rather than skip
// the frame. Consumers clip the rectangle to the image; one entirely outside is empty.
struct Roi {
  cv::Rect rect;          // pixels; empty (width or height 0) = no region this frame
  std::string camera;     // camera whose image the rectangle is in, e.g. "left"
};

}  // namespace visionpipe

// The registry names keep the stereo. prefix they had when the stereo plugin owned the types, so
// that pipelines, `visionpipe plugins` and out-of-tree plugins see no change.
VISIONPIPE_PACKET_TYPE(visionpipe::StereoGeometry, "stereo.geometry",
                       "stereo geometry after rectification: P1, P2, Q, baseline (m), focal (px) and the original K D R T");
VISIONPIPE_PACKET_TYPE(visionpipe::Roi, "stereo.roi",
                       "one integer rectangle in one camera's image (empty = no region this frame)");

// Codecs (codec.hpp).

template <>
struct visionpipe::Codec<visionpipe::StereoGeometry> {
  static constexpr std::uint32_t kLayoutVersion = 2;  // 2: the lens model after the distortion
  static void encode(const StereoGeometry& v, ByteWriter& out) {
    out.matrix(v.P1);
    out.matrix(v.P2);
    out.matrix(v.Q);
    out.matrix(v.R1);
    out.matrix(v.R2);
    out.number(v.baseline_m);
    out.number(v.focal_px);
    for (double x : {v.principal_left.x, v.principal_left.y, v.principal_right.x, v.principal_right.y}) out.number(x);
    out.size(v.image_size);
    out.rect(v.valid_roi_left);
    out.rect(v.valid_roi_right);
    out.matrix(v.K1);
    out.matrix(v.K2);
    for (const std::vector<double>* d : {&v.D1, &v.D2}) {
      out.count(d->size());
      out.numbers(d->data(), d->size());
    }
    out.number(static_cast<std::uint8_t>(v.lens));
    out.matrix(v.R);
    out.matrix(cv::Matx31d(v.T));
    out.size(v.calibration_image_size);
    out.text(v.left_camera);
    out.text(v.right_camera);
    out.text(v.frame);
  }
  static StereoGeometry decode(ByteReader& in) {
    StereoGeometry v;
    v.P1 = in.matrix<3, 4>("P1");
    v.P2 = in.matrix<3, 4>("P2");
    v.Q = in.matrix<4, 4>("Q");
    v.R1 = in.matrix<3, 3>("R1");
    v.R2 = in.matrix<3, 3>("R2");
    v.baseline_m = in.number<double>("baseline_m");
    v.focal_px = in.number<double>("focal_px");
    v.principal_left.x = in.number<double>("principal_left");
    v.principal_left.y = in.number<double>("principal_left");
    v.principal_right.x = in.number<double>("principal_right");
    v.principal_right.y = in.number<double>("principal_right");
    v.image_size = in.size("image_size");
    v.valid_roi_left = in.rect("valid_roi_left");
    v.valid_roi_right = in.rect("valid_roi_right");
    v.K1 = in.matrix<3, 3>("K1");
    v.K2 = in.matrix<3, 3>("K2");
    for (std::vector<double>* d : {&v.D1, &v.D2}) {
      d->resize(in.count("distortion", sizeof(double)));
      for (double& x : *d) x = in.number<double>("distortion");
    }
    const auto lens = in.number<std::uint8_t>("lens");
    if (lens > 1) in.fail("lens", "is " + std::to_string(lens) + ", neither pinhole (0) nor fisheye (1)");
    v.lens = static_cast<LensModel>(lens);
    v.R = in.matrix<3, 3>("R");
    const cv::Matx31d T = in.matrix<3, 1>("T");
    v.T = {T(0), T(1), T(2)};
    v.calibration_image_size = in.size("calibration_image_size");
    v.left_camera = in.text("left_camera");
    v.right_camera = in.text("right_camera");
    v.frame = in.text("frame");
    return v;
  }
};

template <>
struct visionpipe::Codec<visionpipe::Roi> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const Roi& v, ByteWriter& out) {
    out.rect(v.rect);
    out.text(v.camera);
  }
  static Roi decode(ByteReader& in) {
    Roi v;
    v.rect = in.rect("rect");
    v.camera = in.text("camera");
    return v;
  }
};
