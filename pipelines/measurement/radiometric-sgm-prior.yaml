# stereo.sgm with the support-point prior (as sgm-prior.yaml) on tsukuba at 320x240 with the right
# view altered radiometrically (radiometric.yaml): both the support points and the matcher read the
# altered right view. Figures: sgm-prior.yaml.
# Run: build/bin/visionpipe run pipelines/measurement/radiometric-sgm-prior.yaml --output out/radiometric-sgm-prior
extends: radiometric.yaml
name: measurement-radiometric-sgm-prior
description: stereo.support_points narrowing stereo.sgm's search (16 disparities) on Middlebury tsukuba at 320x240 with the right view's exposure, response and vignetting changed.
nodes:
  - id: prior
    stage: stereo.support_points
    params: {num_disparities: 16}
    inputs: {left: small_left.image, right: altered_right.image}

  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16}
    inputs: {prior: prior.prior, prior_spread: prior.spread}
