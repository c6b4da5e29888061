// geometry.triangulate_pixel_offset — the static-target paper's pixel-coordinate-offset method
// (section III.B.2, eqs. 18-23).
//
// Purpose: the target centre found inside the left and right ROIs (ROI-local pixels x1(u1', v1'),
//          x2(u2', v2')) is moved back to full-image pixels by adding each ROI's top-left corner,
//          the pixel offsets A1(Δu1, Δv1) and A2(Δu2, Δv2) (eq. 20); the 3-D point then solves
//          the 4x3 linear system M·X = N built from both 3x4 projection matrices by least squares,
//          X = (MᵀM)⁻¹MᵀN (eq. 23; the rows are written out in triangulation.hpp).
//          The centre of a detection is its box centre; the best-scoring detection of each image
//          is the target.
// Ports:   in  left       (detections)       target in the left image; ROI-local when left_roi is
//                                            connected, else full-image pixels
//          in  right      (detections)       the same for the right image
//          in  left_roi   (stereo.roi)       optional: the ROI the left detection was made in
//          in  right_roi  (stereo.roi)       optional: the ROI the right detection was made in
//          in  geometry   (stereo.geometry)  projection matrices
//          out points     (points3d)         the target, id first_id; none when either image has
//                                            no detection (or an empty ROI) this frame
//          out metrics    (metrics)          per frame: triangulated (0/1) and, when triangulated,
//                                            residual_px (RMS reprojection error of the point in the
//                                            two images), row_difference_px (v1 - v2),
//                                            disparity_px (u1 - u2), left_u_px, left_v_px
// Params:  projection          enum    rectified: P1, P2 of the rectified pair; the frame is the
//                                      left rectified camera | original: K1[I|0] and K2[R|T] of the
//                                      unrectified cameras, centres undistorted with D1, D2 first;
//                                      the frame is the left camera's          default rectified
//          max_row_difference_px double [0, 1e4] rectified only: |v1 - v2| larger than this means
//                                      the two detections are not the same target: no point
//                                      (0 = no check)                          default 4
//          sphere_radius_m     double  [0, 10] the target is a sphere of this radius (metres):
//                                      the centres are corrected for perspective, which moves the
//                                      centre of a sphere's image outwards and would put it r²/Z
//                                      too close (triangulation.hpp); 0 = no correction  default 0
//          first_id            int     [0, 1e6] id of the output point          default 0
// Errors:  process: detections whose image size differs from their ROI's size (a full-image
//          detection given with an ROI, which would add the offset twice); unusable geometry.
//
//   - id: triangulate
//     stage: geometry.triangulate_pixel_offset
//     inputs: {left: circle_left.detections, right: circle_right.detections,
//              left_roi: roi_left.roi, right_roi: roi_right.roi, geometry: rectify.geometry}
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

#include "triangulation.hpp"

namespace visionpipe::geometry {

class TriangulatePixelOffset final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.triangulate_pixel_offset";
  static constexpr std::string_view kSummary =
      "paper's pixel-offset method: ROI-local centres plus ROI offsets, least squares from P1 and P2";
  static constexpr InputPort<Detections> kLeft{"left", "target in the left image (ROI-local with left_roi)"};
  static constexpr InputPort<Detections> kRight{"right", "target in the right image (ROI-local with right_roi)"};
  static constexpr InputPort<Roi> kLeftRoi{"left_roi", "ROI of the left detection", false};
  static constexpr InputPort<Roi> kRightRoi{"right_roi", "ROI of the right detection", false};
  static constexpr InputPort<StereoGeometry> kGeometry{"geometry", "projection matrices of the pair"};
  static constexpr OutputPort<Points3D> kPoints{"points", "the target's position, metres"};
  static constexpr OutputPort<Metrics> kMetrics{"metrics", "residual, row difference and disparity of the pair"};

  struct Params {
    std::string projection = "rectified";
    double max_row_difference_px = 4.0;
    double sphere_radius_m = 0.0;
    int first_id = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}
        .input(kLeft).input(kRight).input(kLeftRoi).input(kRightRoi).input(kGeometry)
        .output(kPoints).output(kMetrics);
  }
  explicit TriangulatePixelOffset(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  // Full-image pixel centre of the best detection, or none (no detection, empty ROI).
  std::optional<cv::Point2d> full_image_center(const Detections& detections, const Roi* roi,
                                               const cv::Size& image_size, const char* side,
                                               std::uint64_t frame) const;
  Params params_;
  std::uint64_t frames_ = 0, triangulated_ = 0, rejected_rows_ = 0;
};

}  // namespace visionpipe::geometry
