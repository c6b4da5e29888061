# gc-zncc.yaml's matcher on tsukuba at 320x240 with the right view altered radiometrically (see
# radiometric.yaml, whose table has the figures of every pair); the matcher node is the only change.
# Run: build/bin/visionpipe run pipelines/measurement/radiometric-gc-zncc.yaml --output out/radiometric-gc-zncc
extends: radiometric.yaml
name: measurement-radiometric-gc-zncc
description: stereo.gc with the zncc data term (16 disparities) on Middlebury tsukuba at 320x240 with the right view's exposure, response and vignetting changed.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, data_term: zncc, lambda: 10, smoothness_width: 0, edge_threshold: 8, edge_factor: 2, max_cycles: 3, smoothness: potts, search: full}
