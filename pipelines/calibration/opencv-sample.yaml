# Stereo calibration from chessboard views: OpenCV's sample pairs left01..left14 / right01..right14
# (640x480, 9x6 inner corners, 25 mm squares; installed by Debian's opencv-doc package; view 10 is
# not shipped). The glob takes the two-digit names only, so the unrelated left.jpg stays out.
#
#   views (left, right) -> calibrate -> <output>/stereo_calibration.yaml   (K1 D1 K2 D2 R T E F,
#                          image size, per-view and total RMS, R1 R2 P1 P2 Q; T in metres)
#
# Run: build/bin/visionpipe run pipelines/calibration/opencv-sample.yaml --output out/calib
# metrics.json then holds rms_px and baseline_m (about 0.44 px and 0.083 m on these views).
# The file feeds stereo.rectify:  params: {calibration: out/calib/stereo_calibration.yaml}
name: calibration-opencv-sample
description: >
  Calibrates OpenCV's sample stereo pair from its 13 chessboard views and writes the calibration
  file (intrinsics, distortion, R, T, RMS, Bouguet rectification).
nodes:
  # Paired by the number in the names (left03.jpg with right03.jpg): a missing or extra file is
  # refused, naming it, instead of shifting every later pair.
  - id: views
    stage: io.image_pairs
    params:
      left: "/usr/share/doc/opencv-doc/examples/data/left[0-9][0-9].jpg"
      right: "/usr/share/doc/opencv-doc/examples/data/right[0-9][0-9].jpg"
      color: gray

  - id: calibrate
    stage: calib.stereo_calibrate
    params: {board_columns: 9, board_rows: 6, square_size_m: 0.025, calibration: stereo_calibration.yaml}
    inputs: {left: views.left, right: views.right}
