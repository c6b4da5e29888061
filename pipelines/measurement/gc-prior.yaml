# Graph cuts (stereo.gc) with the search band from a stereo.support_points node of its own instead
# of the stage's built-in points (the same library and, here, the same defaults, so the same map
# as gc.yaml; a node of its own lets the support points' parameters be set and their prior be
# saved or scored). On tsukuba at 320x240 grey (base.yaml):
#
#   small_left/right -> prior (stereo.support_points) --prior, spread--> match (stereo.gc) -> score, save
#
# Run: build/bin/visionpipe run pipelines/measurement/gc-prior.yaml --output out/gc-prior
#      ... --set prior.grid_step=3   a denser grid of support points
extends: gc.yaml
name: measurement-gc-prior
description: stereo.support_points' triangulated prior as stereo.gc's search band (16 disparities) on Middlebury tsukuba at 320x240.
nodes:
  - id: prior
    stage: stereo.support_points
    params: {num_disparities: 16}
    inputs: {left: small_left.image, right: small_right.image}

  - id: match
    inputs: {prior: prior.prior, prior_spread: prior.spread}
