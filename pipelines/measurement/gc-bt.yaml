# Graph cuts (stereo.gc) with the Birchfield-Tomasi data term and the energy that was stereo.gc's
# default until issue 20 (issue 5's, tuned on tsukuba alone): lambda 10 at any image size
# (smoothness_width 0), a fixed edge threshold of 8 grey levels, edge factor 2; on tsukuba at 320x240
# grey (base.yaml sets the pair, its size and the scoring); the matcher node is the only change.
# Measured at 320x240 grey (nonocc bad > 1 px, invalid counted as bad; the pairs as in
# radiometric.yaml's table), bt vs the defaults (census, gc.yaml):
#   the table in radiometric.yaml; with the right view altered (radiometric-gc-bt.yaml) bt
#   collapses to 94-99 %, because it compares raw intensities.
# At tsukuba's native size bt keeps issue 5's lead there (grey 2.36 %, colour 1.91 %; the
# defaults 2.77 / 2.35 %) and loses the other five pairs (README, "Data term").
# Run: build/bin/visionpipe run pipelines/measurement/gc-bt.yaml --output out/gc-bt
extends: base.yaml
name: measurement-gc-bt
description: Graph cuts (stereo.gc, Birchfield-Tomasi data term, issue 5's energy, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, data_term: bt, lambda: 10, smoothness_width: 0, edge_threshold: 8, edge_factor: 2, max_cycles: 3, smoothness: potts, search: full}
