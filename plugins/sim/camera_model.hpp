// sim: a camera's lens model, OpenCV's conventions: a pinhole with Brown-Conrady distortion
// (cv::projectPoints), or an equidistant fisheye (cv::fisheye, Kannala-Brandt).
//
// Pinhole (lens = kPinhole):
// Normalised undistorted coordinates (x, y) = (X/Z, Y/Z) map to distorted (xd, yd):
//   r2 = x^2 + y^2,  radial = 1 + k1 r2 + k2 r2^2 + k3 r2^3
//   xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2),  yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
// and pixels u = fx xd + cx, v = fy yd + cy (origin at the centre of the top-left pixel), exactly
// what cv::projectPoints computes with distCoeffs (k1, k2, p1, p2, k3).
//
// Rendering goes the other way: each output pixel is undistorted to a ray by Newton's method on the
// 2x2 system (converges to machine precision in a few steps for realistic lenses). Pixels whose
// inverse does not exist or is ambiguous (strong barrel distortion folds the image onto itself at
// large radii) are reported as having no ray; the renderer draws them black with no depth.
//
// Fisheye (lens = kFisheye), what cv::fisheye::projectPoints computes (no skew): a ray at angle
// theta from the axis, azimuth phi, goes to the image radius
//   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
//   (xd, yd) = theta_d (cos phi, sin phi),  u = fx xd + cx,  v = fy yd + cy.
// The image radius grows with the angle, not with tan(angle) as a pinhole's does, so a 130 deg
// field (65 deg off axis) fits a sensor where a pinhole would need 2.1 times the half-width
// (tan 65 deg / 65 deg in radians). Rendering inverts theta_d(theta) by Newton's method on the
// scalar polynomial; a pixel has no ray when the inverse is not unique (theta_d no longer increasing)
// or the angle reaches kFisheyeMaxAngle (rays are kept as (x, y, 1), so 90 deg is out of reach).
#pragma once

namespace visionpipe::sim {

struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool any() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
  bool operator==(const Distortion&) const = default;
};

// cv::fisheye's k1..k4 (equidistant model).
struct FisheyeDistortion {
  double k1 = 0, k2 = 0, k3 = 0, k4 = 0;
  bool operator==(const FisheyeDistortion&) const = default;
};

enum class Lens { kPinhole, kFisheye };

// Largest off-axis angle a fisheye pixel's ray may have (radians, 89 deg): the ray is (x, y, 1).
inline constexpr double kFisheyeMaxAngle = 89.0 * 3.14159265358979323846 / 180.0;

class CameraModel {
 public:
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  Lens lens = Lens::kPinhole;
  Distortion distortion;        // pinhole only
  FisheyeDistortion fisheye;    // fisheye only

  // True when a pixel's ray is not simply K^-1 (u, v, 1): any Brown-Conrady term, or a fisheye.
  bool distorted() const { return lens == Lens::kFisheye || distortion.any(); }

  // Undistorted normalised -> distorted normalised.
  void distort(double x, double y, double& xd, double& yd) const;
  // Distorted normalised -> undistorted normalised; false when there is no unique inverse.
  // (x, y) on input is the starting guess (use xd, yd when unknown).
  bool undistort(double xd, double yd, double& x, double& y) const;
  // Fisheye: the off-axis angle theta whose image radius is theta_d; false when there is none
  // below kFisheyeMaxAngle on the increasing part of theta_d(theta).
  bool fisheye_angle(double theta_d, double& theta) const;

  // Camera-frame point -> pixel; false when the point is not in front of the camera.
  bool project(double X, double Y, double Z, double& u, double& v) const;
  // Pixel -> normalised ray direction (x, y, 1); false when the pixel has no ray.
  bool pixel_to_ray(double u, double v, double& x, double& y) const;
};

}  // namespace visionpipe::sim
