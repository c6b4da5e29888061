# Stereo matching measured against ground truth on REAL data: the Middlebury 2001 "tsukuba" pair
# (384x288, disparities 0-15, ground truth = PGM value / 16, masks nonocc / all / disc).
#
# This pipeline reads the shared data folder that sits beside the repository
# (../shared/data from the repository root, i.e. ../../../shared/data from this file). That data
# is not part of the repository and must not be copied into it; see its README.md for the other
# pairs, their files and GT scales.
#
#   left, right -> match (stereo.bm) -> score (eval.disparity)   -> <output>/metrics.json
#                                    \-> save (io.disparity_writer) <output>/disparity/*.pfm|png
#
# Run:  build/bin/visionpipe run pipelines/measurement/bm.yaml --output out/bm
#       build/bin/visionpipe run pipelines/measurement/sgbm.yaml --output out/sgbm
# The variants bm.yaml and sgbm.yaml extend this file; sgbm.yaml swaps only the matcher node.
# Another pair, e.g. venus:  --set left.files=[<data>/middlebury2001/venus/im2.ppm]
#   --set right.files=[.../im6.ppm] --set score.ground_truth=.../disp2.pgm --set score.scale=8
#   --set score.masks=[.../nonocc.png,.../all.png,.../disc.png] --set match.num_disparities=32
name: measurement-base
description: >
  BM on the Middlebury tsukuba pair from the shared data folder, scored against its ground
  truth (bad-pixel percentages at 0.5/1/2/4 px, mean absolute error, density; all known pixels
  and the nonocc / all / disc masks); the disparity is saved as PFM and as a colour PNG.
nodes:
  - id: left
    stage: io.image_sequence
    params:
      files: [../../../shared/data/middlebury2001/tsukuba/scene1.row3.col3.ppm]
      color: gray
      camera: left

  - id: right
    stage: io.image_sequence
    params:
      files: [../../../shared/data/middlebury2001/tsukuba/scene1.row3.col4.ppm]
      color: gray
      camera: right

  - id: match
    stage: stereo.bm
    params: {num_disparities: 16, block_size: 11}
    inputs: {left: left.image, right: right.image}

  - id: score
    stage: eval.disparity
    params:
      ground_truth: ../../../shared/data/middlebury2001/tsukuba/truedisp.row3.col3.pgm
      scale: 16
      masks:
        - ../../../shared/data/middlebury2001/tsukuba/nonocc.png
        - ../../../shared/data/middlebury2001/tsukuba/all.png
        - ../../../shared/data/middlebury2001/tsukuba/disc.png
    inputs: {disparity: match.disparity}

  - id: save
    stage: io.disparity_writer
    params: {directory: disparity, format: both}
    inputs: {disparity: match.disparity}
