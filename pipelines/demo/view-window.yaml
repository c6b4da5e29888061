# The trajectory-IMU scene (share/scenes/trajectory_imu.yaml: a stereo pair moving past a post,
# 80 frames at 20 fps) in a HighGUI window (view.window, needs a display): both cameras side by
# side, each target's box, and its position projected with the left camera's intrinsics. Keys in
# the window: space pauses / resumes, n steps one frame, q or Esc ends the run.
#
# Run: build/bin/visionpipe run pipelines/demo/view-window.yaml --realtime --output out/view-window
name: demo-view-window
description: the trajectory-IMU scene's two cameras, boxes and positions, watched in a window (view.window)
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/trajectory_imu.yaml}

  - id: view
    stage: view.window
    params:
      tile_width: 480
      positions_intrinsics: [150, 150, 79.5, 59.5]
    inputs:
      images: [scene.image.0, scene.image.1]
      detections: [scene.boxes.0, scene.boxes.1]
      positions: [scene.positions.0]
