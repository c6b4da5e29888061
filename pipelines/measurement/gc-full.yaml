# Graph cuts (stereo.gc) searching every disparity at every pixel (search: full), the matcher
# before issue 20's search band; otherwise gc.yaml. The default (gc.yaml) matches ELAS's support
# points first and searches only each pixel's band around their triangulated prior.
# Measured: see gc.yaml (the two side by side) and README "Search band".
# Run: build/bin/visionpipe run pipelines/measurement/gc-full.yaml --output out/gc-full
extends: gc.yaml
name: measurement-gc-full
description: Graph cuts (stereo.gc, alpha-expansion, 16 disparities) searching the whole disparity range at every pixel, on Middlebury tsukuba at 320x240.
nodes:
  - id: match
    params: {search: full}
