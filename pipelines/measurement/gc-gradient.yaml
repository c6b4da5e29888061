# Graph cuts (stereo.gc at its defaults: census 5x5, 3 grey levels per bit, the support points'
# search band) with the gradient term added to the data term (data_terms.hpp: gradient_weight
# 0.125 differing census bits per grey level/px of difference between the views' horizontal
# central differences, capped at gradient_truncation 8, so 0..1 bit, 0..3 grey levels after
# census_weight, before data_truncation), on tsukuba at 320x240 grey (base.yaml sets the pair, its
# size and the scoring); the matcher node is the only change from gc.yaml. Measured at native
# size, grey, nonocc bad > 1 px (nonocc-lr for sawtooth and map), invalid counted as bad
# (tests/plugins/stereo/gradient_term_test.cpp), plain / right view altered (gain 1.3, gamma 0.8,
# black level 4):
# With the defaults since (truncated linear, lambda 7, the band):
#                                   tsukuba    venus      sawtooth   map        cones      teddy
#   defaults (gradient_weight 0)    2.21/2.21  0.26/0.26  1.24/1.24  0.34/0.36  3.49/3.51  8.07/9.75
# * weight 0.125, truncation 8      1.99/2.05  0.20/0.20  1.24/1.18  0.28/0.36  3.57/3.58  8.22/9.52
# (wins tsukuba, venus and map, loses cones and plain teddy: still off). The sweep below was made
# with the Potts defaults before (lambda 14, the band):
#   defaults (gradient_weight 0)    2.11/2.11  0.48/0.48  1.06/1.06  0.18/0.23  4.10/4.06  9.45/11.05
#   weight 0.125, truncation 8      2.30/2.33  0.43/0.42  1.08/1.02  0.14/0.18  4.14/4.20  9.18/10.62
#   weight 0.25,  truncation 8      2.41/2.40  0.47/0.48  1.12/1.11  0.13/0.15  4.28/4.37  8.93/10.67
#   weight 0.25,  truncation 4      2.44/2.33  0.41/0.41  0.99/0.99  0.12/0.18  4.27/4.29  9.14/10.63
#   weight 0.5,   truncation 4      2.69/2.55  0.65/0.63  1.17/1.12  0.14/0.14  4.92/4.78  9.29/10.76
#   weight 0.5,   truncation 2      2.68/2.69  0.41/0.41  1.00/1.00  0.12/0.18  4.60/4.69  9.35/10.95
#   weight 1,     truncation 4      2.17/2.78  0.65/0.65  1.07/1.05  0.19/0.18  6.07/6.60  9.73/12.03
#   weight 2,     truncation 2      2.37/3.03  0.58/0.56  1.03/1.11  0.20/0.17  7.36/8.14  11.18/14.82
# No setting tried wins every pair: the best (this one) wins venus, map and teddy (and sawtooth
# altered) and loses tsukuba and cones; larger weights lose more. So it is no win across the pairs
# and stays off by default (the smoothness at its census defaults
# throughout; * this pipeline). At 320x240 (this pipeline): tsukuba 4.48 % (gc.yaml 4.42 %).
# Run: build/bin/visionpipe run pipelines/measurement/gc-gradient.yaml --output out/gc-gradient
extends: gc.yaml
name: measurement-gc-gradient
description: Graph cuts (stereo.gc, census plus a gradient term, 16 disparities) on Middlebury tsukuba, scored against its ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, gradient_weight: 0.125, gradient_truncation: 8}
