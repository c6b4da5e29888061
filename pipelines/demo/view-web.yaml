# The trajectory-IMU scene (share/scenes/trajectory_imu.yaml: a stereo pair moving past a post,
# 80 frames at 20 fps) served live to a browser by view.web: both cameras side by side, each
# target's box, and its position projected with the left camera's intrinsics. Paused on the first
# frame (step, resume or quit from the page); the page stays up at the end until quit or Ctrl-C.
#
# Run: build/bin/visionpipe run pipelines/demo/view-web.yaml --realtime --output out/view-web
#      then open http://127.0.0.1:8090/ (the URL is logged)
name: demo-view-web
description: the trajectory-IMU scene's two cameras, boxes and positions, watched in a browser (view.web)
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/trajectory_imu.yaml}

  - id: view
    stage: view.web
    params:
      port: 8090
      start_paused: true
      hold_at_end: true
      tile_width: 480
      positions_intrinsics: [150, 150, 79.5, 59.5]
    inputs:
      images: [scene.image.0, scene.image.1]
      detections: [scene.boxes.0, scene.boxes.1]
      positions: [scene.positions.0]
