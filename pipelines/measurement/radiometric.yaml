# The measurement pipeline (base.yaml: Middlebury tsukuba, grey, 320x240, scored against its
# resampled ground truth) with the RIGHT view altered radiometrically before matching, as by a
# second camera with another exposure, response and lens: image.photometric with gain 1.3
# (+0.38 EV), gamma 0.8, vignetting 0.3 about a centre at 60 % of the width (the left corners,
# farthest from it, keep 70 % of their light before gamma), and a black level of +4 DN. The left view and the ground
# truth are untouched, so the score says what the alteration costs each matcher. sim.scene renders
# the same kind of difference itself (a camera's `gain` and `bias`); this one needs no renderer.
#
#   small_right -> altered_right (image.photometric) -> match.right
#
# Variants (each extends this file and swaps only the matcher node, as bm/sgbm/gc.yaml do base.yaml):
#   radiometric.yaml       StereoBM (block 11)   the base's matcher
#   radiometric-sgbm.yaml  StereoSGBM            radiometric-gc.yaml  graph cuts (stereo.gc, census)
#   radiometric-gc-bt.yaml  graph cuts with Birchfield-Tomasi and issue 5's energy
#   radiometric-sgm.yaml   stereo.sgm (census, 8 paths)
#   radiometric-{gc,sgm}-{rank,zncc}.yaml  the rank and ZNCC data terms (figures in gc-rank.yaml,
#                          gc-zncc.yaml, sgm-rank.yaml, sgm-zncc.yaml)
# Other shared pairs: the --set lines of base.yaml (left.files, right.files, score.*,
# match.num_disparities).
# Measured (2026-12-21, OpenCV 4.6, each pair read grey and scaled to 320x240 as base.yaml does;
# % of nonocc pixels off by more than 1 px, invalid counted as bad; sawtooth and map score their
# nonocc-lr.png mask; 16 disparities, 48 for map, cones and teddy), unaltered -> right view altered:
#   | pair     | BM (bm.yaml)  | SGBM (sgbm.yaml) | GC bt (gc-bt.yaml) | GC (gc.yaml, defaults: census) | SGM (sgm.yaml) | clipped |
#   | tsukuba  | 15.24 -> 18.58 | 5.67 -> 17.02 | 3.11 -> 94.30 | 2.86 -> 2.87 | 4.31 -> 4.45 | 3.34 % |
#   | venus    |  9.15 -> 10.42 | 3.86 ->  5.50 | 3.04 -> 97.92 | 0.46 -> 0.38 | 0.94 -> 0.96 | 0 %    |
#   | sawtooth | 13.01 -> 13.02 | 4.39 ->  8.17 | 0.86 -> 98.31 | 0.81 -> 0.81 | 0.89 -> 0.89 | 0.01 % |
#   | map      | 22.69 -> 23.04 | 15.47 -> 27.03 | 0.58 -> 95.18 | 0.42 -> 0.37 | 0.30 -> 0.52 | 4.86 % |
#   | cones    | 24.20 -> 24.37 | 14.46 -> 44.49 | 9.39 -> 98.46 | 4.37 -> 4.19 | 4.33 -> 4.30 | 0.87 % |
#   | teddy    | 28.32 -> 29.59 | 18.44 -> 49.72 | 17.44 -> 98.82 | 7.34 -> 7.97 | 5.84 -> 6.79 | 2.43 % |
# (GC and SGM: radiometric-gc.yaml, radiometric-sgm.yaml; GC at its defaults since issue 20's
# search band, 2026-12-22: census, truncated linear lambda 7, the support points' band; Potts with
# lambda 14 and the band 4.42 -> 4.41, 0.35 -> 0.41, 0.79 -> 0.79, 0.27 -> 0.24, 5.15 -> 5.26,
# 7.90 -> 8.77 %; Potts searching every disparity
# (gc-full.yaml, the defaults of the smoothness round, 2026-12-21) 4.58 -> 4.57, 0.35 -> 0.41,
# 0.67 -> 0.65, 0.30 -> 0.27, 5.18 -> 4.96, 7.76 -> 8.02 %; with issue 5's smoothness census gave 4.71 -> 4.88,
# 0.85 -> 0.88, 0.83 -> 0.82, 0.32 -> 0.29, 4.71 -> 4.84, 7.73 -> 8.36 %); SGM with its 3x3 median,
# the default since issue 20's data-term round: before it 5.00 -> 5.35, 1.07 -> 1.09, 0.96 ->
# 0.96, 0.39 -> 0.70, 4.67 -> 4.69, 6.24 -> 7.24 %; 2026-12-21.)
# BM's x-Sobel prefilter (a clipped derivative) removes most of an exposure change; SGBM loses
# 2-35 points; stereo.gc compares raw intensities (Birchfield-Tomasi capped at data_truncation
# 20), so a gain of 1.3 puts most costs at the cap, the smoothness term decides and it collapses.
# The census data term (the default of stereo.gc and stereo.sgm) compares the order of
# intensities in a 5x5 window, which the alteration keeps except where it clips: both census
# matchers lose less than a point.
# Clipped: altered_right.clipped_pct, the share of samples pushed past 255 by the gain.
# tests/pipelines/measurement asserts the tsukuba figures of BM, SGBM, GC (census, bt) and SGM.
# Run: build/bin/visionpipe run pipelines/measurement/radiometric.yaml --output out/radiometric-bm
extends: base.yaml
name: measurement-radiometric-bm
description: >
  StereoBM (block 11, 16 disparities) on Middlebury tsukuba at 320x240 with the right view's exposure
  (gain 1.3), response (gamma 0.8), vignetting (0.3) and black level (+4 DN) changed, scored against
  the unchanged ground truth.
nodes:
  - id: altered_right
    stage: image.photometric
    params: {gain: 1.3, gamma: 0.8, vignetting: 0.3, vignetting_centre: [0.6, 0.5], offset_dn: 4}
    inputs: {image: small_right.image}

  - id: match
    inputs: {right: altered_right.image}
