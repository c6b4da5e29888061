# Graph-cut matching (stereo.gc: alpha-expansion, census data term, intensity-adaptive Potts
# smoothness scaled to the image's width, searching each pixel's band around ELAS's support
# points' triangulated prior) on tsukuba; reads the shared data folder (see base.yaml, which sets
# the pair, its size and the scoring). The matcher node is the only change from base.yaml: a
# different `stage` replaces the node's stage and params; the parameters not given are
# stereo.gc's defaults (census 5x5, 3 grey levels per bit, data_truncation 20, lambda 14 at 450 px
# wide, so 10 at 320, edge_threshold 8, edge_factor 3, 2 expansion cycles, search: support_points
# with prior_radius 6).
# Measured with base.yaml's 320x240 grey pair: 4.42 % bad > 1 px on nonocc, 12.6 of the 16 labels
# searched a pixel (every disparity searched, gc-full.yaml: 4.58 %; the band from a
# stereo.support_points node, gc-prior.yaml: 4.42 %; sgbm.yaml: 5.7 %, bm.yaml: 15.2 %, sgm.yaml
# 4.31 %, Birchfield-Tomasi with issue 5's energy, gc-bt.yaml: 3.11 %); the other pairs:
# radiometric.yaml's table. At tsukuba's native 384x288 stereo.gc gives 2.11 % grey, 2.08 %
# colour (every disparity searched 2.77 / 2.40 %; OpenCV SGBM 5.2 %, ELAS 5.28 %).
#      ... --set match.disp12_max_diff=1   adds a left-right check
# Run: build/bin/visionpipe run pipelines/measurement/gc.yaml --output out/gc
#      ... --set match.smoothness=truncated_linear   for the truncated-linear smoothness term
extends: base.yaml
name: measurement-gc
description: Graph cuts (stereo.gc, alpha-expansion, 16 disparities, default energy) on Middlebury tsukuba, scored against its ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16}
