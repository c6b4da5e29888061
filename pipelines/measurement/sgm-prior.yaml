# stereo.sgm with the support-point prior of stereo.support_points (ELAS's idea, issue 20) on
# tsukuba at 320x240 grey (base.yaml); the match node gains the prior and its spread as inputs:
#
#   small_left/right -> prior (stereo.support_points) --prior, spread--> match (stereo.sgm) -> score, save
#
# Support points: a 5-px grid matched over the whole range by census 5x5 summed over 5x5, kept when
# textured, unique (15 %), left-right consistent (2 px) and not isolated; their Delaunay triangles
# give each pixel a plane (prior) and the reach of the triangle's three disparities (spread). SGM
# adds prior_penalty (8, a third of a census window's bits) to every disparity further than
# prior_radius (6 px) + spread from the plane; the rest of the matcher is sgm.yaml's.
# Measured (2026-12-21; nonocc bad > 1 px, invalid counted as bad; sawtooth and map nonocc-lr),
# stereo.sgm's defaults without -> with the prior (both stages at their defaults):
#   | pair     | 320x240 (this pipeline) | altered, 320x240 (radiometric-sgm-prior.yaml) | native | native, altered* | 2x, range 2x | 2x, > 2 px |
#   | tsukuba  | 4.31 -> 4.41 | 4.45 -> 4.44 | 4.33 -> 4.02 | 4.63 -> 4.28 | 31.92 -> 31.77 | 7.06 -> 6.38 |
#   | venus    | 0.94 -> 0.94 | 0.96 -> 0.96 | 0.85 -> 0.84 | 0.85 -> 0.85 |  2.81 ->  3.09 | 1.01 -> 1.22 |
#   | sawtooth | 0.89 -> 0.95 | 0.89 -> 0.96 | 0.91 -> 1.05 | 0.92 -> 1.05 |  4.12 ->  4.61 | 1.28 -> 1.83 |
#   | map      | 0.30 -> 0.28 | 0.52 -> 0.38 | 0.20 -> 0.20 | 0.26 -> 0.23 |  1.03 ->  0.98 | 0.37 -> 0.30 |
#   | cones    | 4.33 -> 4.28 | 4.30 -> 4.29 | 3.31 -> 3.29 | 3.43 -> 3.36 |  4.78 ->  4.71 | 3.41 -> 3.33 |
#   | teddy    | 5.84 -> 5.87 | 6.79 -> 6.80 | 5.95 -> 6.04 | 7.99 -> 7.89 | 10.04 -> 10.45 | 6.27 -> 6.68 |
#   | mean     | 2.77 -> 2.79 | 2.98 -> 2.97 | 2.59 -> 2.57 | 3.01 -> 2.94 |  9.12 ->  9.27 | 3.24 -> 3.29 |
# (320x240: base.yaml's --set lines, 16 disparities, 48 for map, cones, teddy. The native and 2x
# columns were measured with P2 as given, before stereo.sgm scaled it to the width (smoothness_width;
# with it, native without -> with the prior: README "The semi-global matcher"). Native: the
# shared pairs as read, tests/plugins/stereo/support_points_test.cpp; * gain 1.3, gamma 0.8, +4 DN,
# no vignetting. 2x: both views upsampled 2x (INTER_CUBIC), the ground truth and masks 2x
# (nearest) with doubled disparities, the range doubled: an imitation of the later generations'
# sizes; at 2x a 1-px error is half a native pixel, so the last column scores > 2 px.)
# The prior alone (the planes, no matching) is 11.0, 8.6, 10.6, 7.8, 12.2, 20.8 % bad at native
# size, from 2088-4390 support points of which 95-99 % are within 1 px. The prior wins on
# tsukuba, map and cones and loses on sawtooth, teddy and (at 2x) venus: it is no win across the
# data, so stereo.sgm does not use it unless the pipeline connects it. Tried (native, plain, mean
# of the six): the plane +- radius without the spread 2.69-6.55 % (radius 2-8, penalty 4-24); with
# the spread, radius 1-8 and penalty 4-24: 2.57-2.81 % (radius 6, penalty 8 the best; 8/8 2.60);
# uniqueness 25 %, a 3-px grid, 10 neighbours: all worse; border_points: edges (covers every
# pixel) 2.81 % (teddy 7.35 %).
# Run: build/bin/visionpipe run pipelines/measurement/sgm-prior.yaml --output out/sgm-prior
extends: base.yaml
name: measurement-sgm-prior
description: stereo.support_points (ELAS-style support points, Delaunay prior) narrowing stereo.sgm's search (16 disparities) on Middlebury tsukuba at 320x240.
nodes:
  - id: prior
    stage: stereo.support_points
    params: {num_disparities: 16}
    inputs: {left: small_left.image, right: small_right.image}

  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16}
    inputs: {prior: prior.prior, prior_spread: prior.spread}
