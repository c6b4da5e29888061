# Our own semi-global matcher (stereo.sgm, census 5x5) with the gradient term added to the data
# term (data_terms.hpp: gradient_weight 1 differing census bit per grey level/px of difference
# between the views' horizontal central differences, capped at gradient_truncation 4), on
# tsukuba at 320x240 grey (base.yaml sets the pair, its size and the scoring); the matcher node
# is the only change from sgm.yaml. Measured at native size, grey, nonocc bad > 1 px (nonocc-lr
# for sawtooth and map), invalid counted as bad (tests/plugins/stereo/gradient_term_test.cpp),
# plain / right view altered (gain 1.3, gamma 0.8, black level 4):
#                                   tsukuba    venus      sawtooth   map        cones      teddy
#   defaults (gradient_weight 0)    4.38/4.56  0.80/0.81  0.82/0.83  0.23/0.31  3.26/3.35  5.81/7.78
#   weight 0.25, truncation 16      4.12/4.23  0.87/0.87  0.93/0.91  0.28/0.32  3.32/3.42  5.79/7.58
#   weight 0.5,  truncation 16      4.10/4.26  0.93/0.93  1.03/1.01  0.38/0.40  3.49/3.58  5.90/7.60
#   weight 1,    truncation 16      4.34/4.49  1.06/1.04  1.19/1.18  0.52/0.64  3.75/3.81  6.12/7.62
#   weight 2,    truncation 16      4.68/5.38  1.41/1.37  1.53/1.58  2.35/3.97  4.23/4.40  6.55/8.11
#   weight 0.25, truncation 8       4.15/4.24  0.83/0.83  0.88/0.86  0.23/0.28  3.22/3.31  5.70/7.54
#   weight 0.5,  truncation 8       4.01/4.14  0.86/0.86  0.93/0.90  0.27/0.27  3.24/3.31  5.66/7.51
#   weight 1,    truncation 8       4.01/4.01  0.94/0.92  1.06/1.03  0.35/0.37  3.34/3.44  5.86/7.50
#   weight 0.5,  truncation 4       4.16/4.33  0.81/0.81  0.85/0.84  0.24/0.29  3.21/3.28  5.58/7.45
# * weight 1,    truncation 4       3.98/4.10  0.84/0.83  0.90/0.88  0.24/0.28  3.18/3.24  5.59/7.40
#   weight 2,    truncation 4       3.82/3.92  0.90/0.89  1.04/1.01  0.31/0.35  3.26/3.35  5.75/7.36
#   weight 2,    truncation 2       3.92/4.20  0.81/0.81  0.86/0.84  0.26/0.28  3.18/3.29  5.48/7.30
# A small truncation is what helps (a large one lets the derivative's noise in): with it the term
# wins tsukuba, cones and teddy, plain and altered, but every setting tried loses venus and
# sawtooth (by 0.01-0.14 points at truncation 8 or less; this one: 0.04, 0.08, and map 0.01
# plain), so it is no win across the pairs and stays off by default (p1, p2 at their census
# defaults throughout; * this pipeline). At 320x240 (this pipeline): tsukuba 4.08 % (sgm.yaml
# 4.31 %).
# Run: build/bin/visionpipe run pipelines/measurement/sgm-gradient.yaml --output out/sgm-gradient
extends: sgm.yaml
name: measurement-sgm-gradient
description: Semi-global matching (stereo.sgm, census 5x5 plus a gradient term, 8 paths, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16, gradient_weight: 1, gradient_truncation: 4}
