# two-robots.yaml on a TUM RGB-D recording (io.tum_rgbd: colour and registered 16-bit depth paired
# by time), here the one two-robots-tum-export.yaml writes of the same scene: the depth stages take
# a recorded camera as they take the simulated one. The boxes and the truth come from the scene
# (sim.scene, matched to the recording by timestamp; a TUM recording holds neither). The depth is
# registered already, so depth.at_detections' two cameras are one (share/rigs/
# cooperative_rgbd_registered.yaml: its registration is the identity).
#
#   build/bin/visionpipe run pipelines/cooperative/two-robots-tum-export.yaml --output out/two-robots-tum
#   build/bin/visionpipe run pipelines/cooperative/two-robots-tum.yaml --output out/two-robots-tum-read
#   (another recording: --var recording=PATH)
# Measured (30 positions): mean 1.48 mm, max 2.16 mm, per axis mean |e| 1.02 / 0.72 / 0.71 mm,
# mean NEES 3.50; two-robots.yaml on the same frames in memory: 1.46 / 2.26 mm. The difference is the
# 16-bit depth's 0.2 mm steps and the registration done once before writing (at the exporter's
# colour pixels) instead of at reading. Bounds: tests/pipelines/cooperative/two_robots_test.cpp.
name: cooperative-two-robots-tum
description: robot 1 locates robot 2 from a TUM RGB-D recording (colour + registered depth), per-axis errors
vars:
  recording: ../../out/two-robots-tum/recording
  depth_model: ../../share/depth/underwater-linear.yaml
frames:
  - {rig: ../../share/rigs/cooperative_rgbd_registered.yaml, parent: body}
nodes:
  - id: tum
    stage: io.tum_rgbd
    params: {folder: "${recording}"}
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/cooperative_two_robots.yaml}
  - id: correct
    stage: depth.correct_linear
    params: {model: "${depth_model}"}
    inputs: {depth: tum.depth}
  - id: locate
    stage: depth.at_detections
    params: {cameras: ../../share/rigs/cooperative_rgbd_registered.yaml, color_camera: rgb, depth_camera: depth,
             statistic: median, window_fraction: 0.2, edge_threshold_m: 0.02, surface_offset_m: 0.175}
    inputs: {detections: scene.boxes.0, depth: correct.depth}
  - id: to_body
    stage: geometry.transform
    params: {target_frame: body, source_frame: rgb}
    inputs: {points: locate.points}
  - id: evaluate
    stage: eval.position
    params: {log_each_frame: false}
    inputs: {estimate: to_body.points, truth: scene.positions_body}
