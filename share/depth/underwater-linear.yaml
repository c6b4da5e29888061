# Written by: visionpipe run pipelines/cooperative/depth-correction-fit.yaml --output out/fit (out/fit/underwater-linear.yaml)
# true = a * measured + b (metres), least squares over (measured, true) depth pairs; written by depth.fit_linear
depth_linear_model:
  a: 0.7779742697228107
  b_m: 0.0729555110730904
  pairs: 571383
  rms_residual_m: 0.005606909468672902
  max_residual_m: 0.03658757160769088
  measured_min_m: 0.2727455496788025
  measured_max_m: 3.5786283016204834
