// stereo.rectify_detections — boxes found in an original (distorted, unrectified) camera image,
// moved into that camera's rectified image, so that they fit a disparity map of the rectified pair.
//
// Purpose: a detector that runs on the camera's own image (or a renderer's boxes, a perfect
//          detector) gives boxes in that image; stereo.rectify's output, and every matcher and
//          triangulator after it, work in the rectified image. Behind a lens with strong
//          distortion (a 130 deg lens, or a flat port under water, whose refraction is a radial
//          distortion: share/rigs/panoramic_pair_underwater.yaml) the two differ by tens of pixels
//          near the border. Each box's outline is sampled (`edge_samples` points per edge, corners
//          included), every point undistorted and rectified with the geometry's original K, D and
//          its R, P of the chosen view (by Newton steps, visionpipe/common/undistort_points.hpp:
//          cv::undistortPoints' fixed-point iteration runs off on a flat port's model; a fisheye
//          geometry's points by cv::fisheye::undistortPoints), and the new
//          box is the smallest box holding the moved outline, clipped to the rectified image.
//          `outline: box` moves the box itself: the new box holds whatever the old one held, but
//          its corners bulge outwards under a pincushion; `outline: ellipse` moves the ellipse
//          inscribed in it, a round object's silhouette (spheres, balls), for a tighter box.
//          Measured on a 300 mm sphere up to 38 deg off the underwater pair's axis: the new box is
//          within 2.5 px (ellipse) / 9.2 px (box, always holding it) of the box of the sphere's
//          rectified silhouette (tests/plugins/stereo/rectify_detections_test.cpp).
// Output:  detections with the same scores and labels, in the rectified image's pixels (the SDK's
//          convention, origin at the centre of the top-left pixel), camera and size of the
//          rectified view. A box that falls outside the rectified image altogether, or reaches
//          where the lens model has no inverse, is dropped (counted in dropped_count). A box within
//          border_margin_px of the ORIGINAL image's border was cut by it and is dropped too
//          (cut_count): rectification moves it inwards (a flat port's pincushion does), where a
//          consumer's own border check (geometry.triangulate_disparity's border_margin_px, the
//          same default) no longer sees that the object was cut.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.rectify_detections`.
// Errors:  process (names the frame): a geometry without the original calibration (no K of the
//          view, or a zero size), detections made on an image of another size than the
//          calibration's.
//
//   - id: boxes_rectified
//     stage: stereo.rectify_detections
//     params: {view: left}
//     inputs: {detections: detector.detections, geometry: rectify.geometry}
#pragma once

#include <cstdint>
#include <string>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

namespace visionpipe::stereo {

class RectifyDetections final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.rectify_detections";
  static constexpr std::string_view kSummary =
      "boxes from an original (distorted) camera image moved into its rectified image";
  static constexpr InputPort<Detections> kDetections{"detections", "boxes in the original camera image"};
  static constexpr InputPort<StereoGeometry> kGeometry{"geometry", "the pair's geometry (stereo.rectify)"};
  static constexpr OutputPort<Detections> kRectified{"detections", "the boxes in the rectified image"};

  struct Params {
    std::string view = "left";
    std::string outline = "box";
    int edge_samples = 16;
    double border_margin_px = 1;  // as geometry.triangulate_disparity's
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit RectifyDetections(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::uint64_t frames_ = 0, boxes_ = 0, dropped_ = 0, cut_ = 0;
};

}  // namespace visionpipe::stereo
