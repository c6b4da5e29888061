# Graph-cut matching (stereo.gc: alpha-expansion, census data term, intensity-adaptive
# truncated-linear smoothness scaled to the image's width, searching each pixel's band around ELAS's
# support points' triangulated prior) on tsukuba; reads the shared data folder (see base.yaml, which
# sets the pair, its size and the scoring). The matcher node is the only change from base.yaml: a
# different `stage` replaces the node's stage and params; the parameters not given are stereo.gc's
# defaults (census 5x5, 3 grey levels per bit, data_truncation 20, truncated linear min(|a - b|, 2)
# with lambda 7 at 450 px wide, so 5 at 320, edge_threshold 8, edge_factor 3, 2 expansion cycles,
# search: support_points with prior_radius 6).
# Measured with base.yaml's 320x240 grey pair: 2.86 % bad > 1 px on nonocc (every disparity
# searched, gc-full.yaml: 3.01 %; the band from a stereo.support_points node, gc-prior.yaml: the
# same 2.86 %; Potts with lambda 14, the defaults before: 4.42 %; sgbm.yaml: 5.7 %, bm.yaml: 15.2 %,
# sgm.yaml 4.31 %, Birchfield-Tomasi with issue 5's energy, gc-bt.yaml: 3.11 %); the other pairs:
# radiometric.yaml's table. At tsukuba's native 384x288 stereo.gc gives 2.21 % grey, 2.32 %
# colour (OpenCV SGBM 5.2 %, ELAS 5.28 %).
#      ... --set match.disp12_max_diff=1   adds a left-right check
# Run: build/bin/visionpipe run pipelines/measurement/gc.yaml --output out/gc
#      ... --set match.smoothness=potts --set match.lambda=14   for the Potts smoothness term
extends: base.yaml
name: measurement-gc
description: Graph cuts (stereo.gc, alpha-expansion, 16 disparities, default energy) on Middlebury tsukuba, scored against its ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16}
