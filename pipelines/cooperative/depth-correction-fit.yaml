# The underwater depth correction (the RGB-D + IMU cooperative localisation paper, section 4.2):
# fit true = a * measured + b by least squares over the depth camera's pixels, measured against the
# exact depth, and write the model depth.correct_linear reads. The paper fitted
# D_corrected = 0.778 D_measured + 7.289 (cm) against a plate moved along a ruler; here the
# synthetic sensor reads (true - b) / a with the paper's a and b (depth.sensor_model's underwater
# mode, plus its distance-dependent noise and edge holes), and the fit should give them back.
#
#   scene.depth.1 (exact, depth1) ─ sensor (underwater bias, noise, holes) ─ fit.measured
#   scene.depth.1 ─────────────────────────────────────────────────────────── fit.truth
#
# Run: visionpipe run pipelines/cooperative/depth-correction-fit.yaml --output out/fit
#      -> out/fit/underwater-linear.yaml; metrics.json: fit a, b_mm, rms_residual_mm, max_residual_mm;
#         out/fit/underwater-linear-fit.png: the pairs, the line and the residuals (in `compare`'s report)
# Measured (30 frames, stride 4: 519 936 pairs, measured depths 0.15-3.5 m): see the bounds in
# tests/pipelines/cooperative/two_robots_test.cpp. share/depth/underwater-linear.yaml is this
# run's file, shipped so that two-robots.yaml runs on its own.
name: cooperative-depth-correction-fit
description: least-squares fit of the underwater depth correction true = a * measured + b (the paper's Eq. 12)
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/cooperative_two_robots.yaml, antialias: "off"}   # the colour image is not used here
  - id: sensor
    stage: depth.sensor_model
    params: {noise_model: quadratic, noise_k: 0.0012, max_range_m: 3.5, edge_threshold_m: 0.05,
             underwater: true, underwater_a: 0.778, underwater_b_m: 0.07289, seed: 11}
    inputs: {depth: scene.depth.1}
  - id: fit
    stage: depth.fit_linear
    params: {path: underwater-linear.yaml, plot: underwater-linear-fit.png, stride: 4}
    inputs: {measured: sensor.depth, truth: scene.depth.1}
