# The measurement comparison on a HARDER synthetic pair (issue 20: do the matchers' defaults hold
# on pairs like Middlebury 2005/2006/2014, which the shared data lacks?): sim.scene renders
# share/scenes/measurement_hard_pair.yaml (560x380 grey, baseline 0.16 m, f = 480 px: a plain
# wall and a plain cabinet face, large textureless surfaces; a textured poster, floor, slanted
# board, ball on a pedestal and a post at 0.72 m; disparities 24..107 px; the right view exposed
# with gain 1.2 and bias -8) with the exact disparity f*B/Z of the left view, which eval.disparity
# takes on its ground_truth input (no masks: every pixel is scored, occluded ones and the left
# columns no right pixel reaches included, as in synthetic-base.yaml).
#
#   scene -> image.0, image.1 -> match (stereo.sgbm) -> score (eval.disparity) -> <output>/metrics.json,
#        \-> disparity.0 (exact) ----------------/                            <output>/disparity/ground_truth_*.png, error_*.png
#                                                \-> save (io.disparity_writer) <output>/disparity/disparity_*.pfm|png
#         \-> save_truth (io.disparity_writer) <output>/disparity/truth_*.pfm (for scoring regions)
#
# Variants (the matcher node is the only change): synthetic-hard-gc.yaml (stereo.gc defaults:
# census, the support points' search band), synthetic-hard-gc-full.yaml (search: full),
# synthetic-hard-sgm.yaml (stereo.sgm defaults). The same scene with equal exposure:
#   --set scene.scene=share/scenes/measurement_hard_pair_same_exposure.yaml   (from the repository root)
# Nothing here reads the shared data folder: this runs anywhere.
# Measured (560x380, 112 disparities, two threads): bad > 1 px and > 2 px over all 212800 pixels,
# then bad > 1 px over the pixels the right view sees (tests/pipelines/measurement's
# score_hard_pair_regions): the textured surfaces, the plain wall, the plain cabinet face; the
# match node's time in the run (load average 3.5 on the two shared cores: not quiet figures).
#   right view exposed 1.2x - 8       all >1  all >2  textured  wall   cabinet  time
#   SGBM (this file)                  66.27   65.65   26.08     93.77   98.65   0.08 s
#   stereo.sgm (synthetic-hard-sgm)   55.59   54.10    2.01     94.47   98.26   0.23 s
#   stereo.gc band (default, -gc)     53.85   50.81    5.55     83.47  100.00   8.2 s (quiet)
#   stereo.gc search: full (-gc-full) 49.93   46.87    6.59     63.46  100.00  17.5 s (quiet)
#   the two with Potts lambda 14      57.12   51.85   13.04     83.47  100.00   9.9 s
#     (the defaults before)           53.96   49.07   13.77     63.46  100.00  20.2 s
#   exposed alike (the --set below)
#   SGBM                              65.30   64.33   25.30     92.77   95.06   0.08 s
#   stereo.sgm                        55.56   54.08    2.07     94.28   98.21   0.23 s
#   stereo.gc band                    49.66   46.24    6.38     63.39  100.00
#   stereo.gc search: full            50.33   46.91
#   the two with Potts lambda 14      60.36   54.83   15.19     90.18  100.00   8.4 s
#                                     52.57   47.25   12.74     63.37  100.00  19.8 s
# No matcher recovers the plain surfaces (nothing but noise to match there: what fills them is the
# smoothness or the band's interpolation); on the textured ones stereo.sgm wins by far, stereo.gc
# with Potts lost 13 % in steps of its piecewise-constant labels across the ball, floor and slanted
# board (truncated linear, the default since, 5.55 %),
# SGBM leaves its 111 left columns without disparity. The exposure difference costs the census
# matchers nothing beyond the plain surfaces' fill and SGBM about a point. On the plain wall
# stereo.gc's full search does better than the band (63 against 83-90 %), which carries the ball's
# and board's disparities across it; the band is 2.0-2.4x faster.
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-hard-base.yaml --output out/hard-sgbm
# The working-distance check: the post at 0.72 m is the nearest surface (f B / Z = 106.7 px);
# 112 disparities cover it.
name: measurement-synthetic-hard-sgbm
description: >
  StereoSGBM on a harder synthetic 560x380 grey pair rendered by sim.scene (large textureless
  surfaces, 24..107 px of disparity, an exposure difference), scored against the scene's exact
  disparity; disparity, ground truth and error images saved.
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/measurement_hard_pair.yaml}

  - id: match
    stage: stereo.sgbm
    params:
      num_disparities: 112
      block_size: 5
      p1: 200
      p2: 800
      working_distance_m: 0.72
      baseline_m: 0.16
      horizontal_fov_deg: 60.5129
      image_width_px: 560
    inputs: {left: scene.image.0, right: scene.image.1}

  - id: score
    stage: eval.disparity
    params: {images: both, directory: disparity}
    inputs: {disparity: match.disparity, ground_truth: scene.disparity.0}

  - id: save
    stage: io.disparity_writer
    params: {directory: disparity, format: both}
    inputs: {disparity: match.disparity}

  - id: save_truth
    stage: io.disparity_writer
    params: {directory: disparity, filename: "truth_{index:06}", format: pfm}
    inputs: {disparity: scene.disparity.0}
