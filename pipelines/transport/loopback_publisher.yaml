# The publishing half of pipelines/transport/loopback.yaml: the moving stereo rig of
# share/scenes/trajectory_imu.yaml (80 frames at 20 Hz), its target's world positions and its left
# camera's 160x120 images published over DDS; the positions are also written here, in process, so
# that the subscriber's file can be compared with what was sent.
#
# Run: visionpipe launch pipelines/transport/loopback.yaml --output out/loopback
name: transport-loopback-publisher
description: synthetic positions (points3d) and images published on loopback/positions and loopback/images
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/trajectory_imu.yaml}
  - id: send_positions
    stage: transport.publish
    params: {topic: loopback/positions, type: points3d, wait_for_subscribers: 1}
    inputs: {packets: scene.positions_world}
  - id: send_images
    stage: transport.publish
    params: {topic: loopback/images, type: image, wait_for_subscribers: 1}
    inputs: {packets: scene.image.0}
  - id: positions
    stage: io.positions_writer
    params: {path: positions_sent.csv}
    inputs: {points: scene.positions_world}
