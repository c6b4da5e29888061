# Graph-cut matching (stereo.gc: alpha-expansion, Birchfield-Tomasi data term, intensity-adaptive
# Potts smoothness) on tsukuba; reads the shared data folder (see base.yaml, which sets the pair,
# its size and the scoring). The matcher node is the only change from base.yaml: a different
# `stage` replaces the node's stage and params; the parameters not given are stereo.gc's defaults
# (lambda 10, data_truncation 20, edge_threshold 8, edge_factor 2, 3 expansion cycles).
# Measured with base.yaml's 320x240 grey pair: 3.1 % bad > 1 px on nonocc (sgbm.yaml: 5.7 %,
# bm.yaml: 15.2 %), about 0.5 s of CPU for the match; at tsukuba's native 384x288 in colour
# stereo.gc gives 1.91 % (OpenCV SGBM 5.2 %).
#      ... --set match.disp12_max_diff=1   adds a left-right check (4.1 % nonocc at 98 % density)
# Run: build/bin/visionpipe run pipelines/measurement/gc.yaml --output out/gc
#      ... --set match.smoothness=truncated_linear   for the truncated-linear smoothness term
extends: base.yaml
name: measurement-gc
description: Graph cuts (stereo.gc, alpha-expansion, 16 disparities, default energy) on Middlebury tsukuba, scored against its ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16}
