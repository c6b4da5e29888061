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
# Measured (2026-12-21; nonocc bad > 1 px, invalid counted as bad; sawtooth and map nonocc-lr), at
# native size, grey, sgm.yaml's defaults without -> with the prior:
#   | pair     | plain         | right view altered (gain 1.3, gamma 0.8, +4) | upsampled 2x, range 2x |
#   | tsukuba  | 4.33 -> 4.02  | 4.63 -> 4.28 | 31.92 -> 31.79 |
#   | venus    | 0.85 -> 0.84  | 0.85 -> 0.84 |  2.81 ->  3.08 |
#   | sawtooth | 0.91 -> 1.06  | 0.92 -> 1.06 |  4.12 ->  4.60 |
#   | map      | 0.20 -> 0.20  | 0.26 -> 0.23 |  1.03 ->  0.98 |
#   | cones    | 3.31 -> 3.28  | 3.43 -> 3.36 |  4.78 ->  4.72 |
#   | teddy    | 5.95 -> 6.13  | 7.99 -> 8.00 | 10.04 -> 10.47 |
#   | mean     | 2.59 -> 2.59  | 3.01 -> 2.96 |  9.12 ->  9.27 |
# The prior alone (the planes, no matching) is 11.0, 8.6, 10.6, 7.8, 12.2, 20.8 % bad. The prior
# wins on tsukuba, map and cones and loses on sawtooth and teddy (and on venus when upsampled): no
# win across the data, so it is not on by default. Tried (plain, means of the six): plane +- radius
# without the spread 2.69-6.55 % (radius 2-8, penalty 4-24); with the spread radius 1-8 and penalty
# 4-24 2.59-2.81 %; uniqueness 25 %, 3-px grid, 10 neighbours all worse; border_points: edges
# (covers every pixel) 2.81 % (teddy 7.35 %).
# At 320x240 (this pipeline): see the README's matcher section; tests/pipelines/measurement asserts it.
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
