// sim: pinhole camera with Brown-Conrady distortion, OpenCV's convention.
//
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
#pragma once

namespace visionpipe::sim {

struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool any() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
  bool operator==(const Distortion&) const = default;
};

class CameraModel {
 public:
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  Distortion distortion;

  // Undistorted normalised -> distorted normalised.
  void distort(double x, double y, double& xd, double& yd) const;
  // Distorted normalised -> undistorted normalised; false when there is no unique inverse.
  // (x, y) on input is the starting guess (use xd, yd when unknown).
  bool undistort(double xd, double yd, double& x, double& y) const;

  // Camera-frame point -> pixel; false when the point is not in front of the camera.
  bool project(double X, double Y, double Z, double& u, double& v) const;
  // Pixel -> normalised ray direction (x, y, 1); false when the pixel has no ray.
  bool pixel_to_ray(double u, double v, double& x, double& y) const;
};

}  // namespace visionpipe::sim
