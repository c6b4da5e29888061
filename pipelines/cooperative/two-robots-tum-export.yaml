# two-robots.yaml's recording as an RGB-D camera with registered depth would give it, in the TUM
# RGB-D benchmark's layout (io.tum_rgbd_writer): robot 1's colour images and its depth camera's
# measured depth (underwater bias, noise, holes, as two-robots.yaml's sensor) registered to the
# colour image (depth.at_detections' aligned_depth, the registration through the frame tree),
# 16-bit at 5000 per metre. two-robots-tum.yaml reads it back with io.tum_rgbd.
#
#   build/bin/visionpipe run pipelines/cooperative/two-robots-tum-export.yaml --output out/two-robots-tum
#   -> out/two-robots-tum/recording/{rgb,depth}/<t>.png, rgb.txt, depth.txt
name: cooperative-two-robots-tum-export
description: the two-robot scene's colour and registered depth written as a TUM RGB-D recording
frames:
  - {rig: ../../share/rigs/cooperative_rgbd.yaml, parent: body}
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/cooperative_two_robots.yaml}
  - id: sensor
    stage: depth.sensor_model
    params: {noise_model: quadratic, noise_k: 0.0012, max_range_m: 3.5, edge_threshold_m: 0.05,
             underwater: true, underwater_a: 0.778, underwater_b_m: 0.07289, seed: 12}
    inputs: {depth: scene.depth.1}
  - id: register
    stage: depth.at_detections
    params: {cameras: ../../share/rigs/cooperative_rgbd.yaml, color_camera: rgb1, depth_camera: depth1}
    inputs: {detections: scene.boxes.0, depth: sensor.depth}
  - id: record
    stage: io.tum_rgbd_writer
    params: {folder: recording}
    inputs: {rgb: scene.image.0, depth: register.aligned_depth}
