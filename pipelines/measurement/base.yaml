# Stereo matching measured against ground truth on REAL data, at the measurement paper's size: the
# Middlebury 2001 "tsukuba" pair (384x288 colour, disparities 0-15, ground truth = PGM value / 16,
# masks nonocc / all / disc) read as grey and scaled to 320x240 (cv::INTER_AREA). The evaluation
# resamples the ground truth and the masks to 320x240 with nearest neighbour and multiplies the
# disparities by 320/384 (resize_ground_truth), so the scores are against the true disparities of
# the scaled pair.
#
# This pipeline reads the Middlebury 2001 pairs under the data folder ${data} (give it with --var
# data=DIR or VISIONPIPE_DATA; share/datasets.yaml names each set, where it comes from and its
# checksums; `visionpipe data verify DIR` checks a copy). That data is not part of the repository
# and must not be copied into it; see its README.md for the other pairs, their files and GT scales.
#
#   left  -> small_left  -\
#   right -> small_right --> match (stereo.bm) -> score (eval.disparity)  -> <output>/metrics.json,
#                                               |                           <output>/disparity/ground_truth_*.png,
#                                               |                           <output>/disparity/error_*.png
#                                               \-> save (io.disparity_writer) <output>/disparity/*.pfm|png
# The two colour PNGs (the map and its ground truth) use one colour map and one range; the error
# image is black where |d - gt| <= 1 px, red where it is more, yellow where the matcher gave no
# disparity, grey outside the nonocc mask or where the ground truth is unknown.
#
# Variants (each extends this file and swaps only the matcher node):
#   bm.yaml    StereoBM         build/bin/visionpipe run pipelines/measurement/bm.yaml   --output out/bm
#   sgbm.yaml  StereoSGBM       build/bin/visionpipe run pipelines/measurement/sgbm.yaml --output out/sgbm
#   gc.yaml    graph cuts (stereo.gc, census by default)
#   gc-bt.yaml  graph cuts with Birchfield-Tomasi and issue 5's energy
#   sgm.yaml   our own semi-global matcher (stereo.sgm: census, 8 paths)
#   sgm-lr.yaml  stereo.sgm's two views + stereo.lr_check + stereo.remove_small_segments
#   ncc.yaml   zero-mean NCC with a left-right check (stereo.ncc)
#   sgbm-wls.yaml  SGBM + WLS post-filter
#   radiometric.yaml (BM), radiometric-sgbm.yaml, radiometric-gc.yaml, radiometric-gc-bt.yaml,
#                  radiometric-sgm.yaml: the right view's exposure,
#                  gamma and vignetting changed by image.photometric before matching
# Native resolution (the figures of the shared data's README, 384x288): native.yaml (BM) and
# native-sgbm.yaml drop the two resize nodes.
# Synthetic pair with exact ground truth from sim.scene: synthetic-base.yaml and its variants.
# Another pair, e.g. venus (434x383, GT value / 8; at 320 px wide its disparities reach 14):
#   --set left.files=[<data>/middlebury2001/venus/im2.ppm] --set right.files=[.../im6.ppm]
#   --set score.ground_truth=.../disp2.pgm --set score.scale=8
#   --set score.masks=[.../nonocc.png,.../all.png,.../disc.png] --set match.num_disparities=16
# (map and cones/teddy need num_disparities 48 at 320 px; pairs without masks: --set score.masks=[]
#  --set "score.error_mask=''"). The figures per pair and matcher are in the measurement notes.
name: measurement-base
description: >
  BM on the Middlebury tsukuba pair scaled to 320x240 grey, scored against its ground truth
  resampled to that size (bad-pixel percentages at 0.5/1/2/4 px, mean absolute error, density; all
  known pixels and the nonocc / all / disc masks); the disparity is saved as PFM and as a colour
  PNG, beside the colour-mapped ground truth and an error image.
nodes:
  - id: left
    stage: io.image_sequence
    params:
      files: ["${data}/middlebury2001/tsukuba/scene1.row3.col3.ppm"]
      color: gray
      camera: left

  - id: right
    stage: io.image_sequence
    params:
      files: ["${data}/middlebury2001/tsukuba/scene1.row3.col4.ppm"]
      color: gray
      camera: right

  - id: small_left
    stage: image.resize
    params: {width: 320, height: 240, interpolation: area}
    inputs: {image: left.image}

  - id: small_right
    stage: image.resize
    params: {width: 320, height: 240, interpolation: area}
    inputs: {image: right.image}

  - id: match
    stage: stereo.bm
    params: {num_disparities: 16, block_size: 11}
    inputs: {left: small_left.image, right: small_right.image}

  - id: score
    stage: eval.disparity
    params:
      ground_truth: ${data}/middlebury2001/tsukuba/truedisp.row3.col3.pgm
      scale: 16
      masks:
        - ${data}/middlebury2001/tsukuba/nonocc.png
        - ${data}/middlebury2001/tsukuba/all.png
        - ${data}/middlebury2001/tsukuba/disc.png
      resize_ground_truth: true
      images: both
      directory: disparity
      error_mask: nonocc
    inputs: {disparity: match.disparity}

  - id: save
    stage: io.disparity_writer
    params: {directory: disparity, format: both}
    inputs: {disparity: match.disparity}
