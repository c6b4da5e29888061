# Test scene for pipelines/panoramic/pairs.yaml: the panoramic robot's rig (copied from
# share/scenes/panoramic_robot.yaml) with one 300 mm target in front of each pair, at 1.5, 1.6, 1.7
# and 1.8 m from the rig's centre, moving 5 cm sideways per frame; two frames.
name: panoramic-four-targets
fps: 10
frames: 2
seed: 2
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
rig:
  pose: {position: [0, 0, 0.30]}
  cameras:
    - name: pair0_left
      intrinsics: &panoramic {fx: 200, fy: 200, cx: 428.5, cy: 199.5, width: 858, height: 400}
      pose: {position: [0.100000, 0.050000, 0], yaw_deg: 0}
    - name: pair0_right
      intrinsics: *panoramic
      pose: {position: [0.100000, -0.050000, 0], yaw_deg: 0}
    - name: pair1_left
      intrinsics: *panoramic
      pose: {position: [-0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair1_right
      intrinsics: *panoramic
      pose: {position: [0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair2_left
      intrinsics: *panoramic
      pose: {position: [-0.100000, -0.050000, 0], yaw_deg: 180}
    - name: pair2_right
      intrinsics: *panoramic
      pose: {position: [-0.100000, 0.050000, 0], yaw_deg: 180}
    - name: pair3_left
      intrinsics: *panoramic
      pose: {position: [0.050000, -0.100000, 0], yaw_deg: 270}
    - name: pair3_right
      intrinsics: *panoramic
      pose: {position: [-0.050000, -0.100000, 0], yaw_deg: 270}
  stereo_pairs:
    - {left: pair0_left, right: pair0_right}
    - {left: pair1_left, right: pair1_right}
    - {left: pair2_left, right: pair2_right}
    - {left: pair3_left, right: pair3_right}
objects:
  - name: target0
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [[1.5, 0, 0.15], [1.5, 0.05, 0.15]]}
    material: {color: [235, 235, 240], texture: {type: noise, color2: [120, 120, 140], scale: 0.03, octaves: 3}}
  - name: target1
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [[0, 1.6, 0.15], [-0.05, 1.6, 0.15]]}
    material: {color: [235, 235, 240], texture: {type: noise, color2: [120, 120, 140], scale: 0.03, octaves: 3}}
  - name: target2
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [[-1.7, 0, 0.15], [-1.7, -0.05, 0.15]]}
    material: {color: [235, 235, 240], texture: {type: noise, color2: [120, 120, 140], scale: 0.03, octaves: 3}}
  - name: target3
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [[0, -1.8, 0.15], [0.05, -1.8, 0.15]]}
    material: {color: [235, 235, 240], texture: {type: noise, color2: [120, 120, 140], scale: 0.03, octaves: 3}}
  - name: floor
    type: plane
    material: {color: [140, 120, 100], texture: {type: checker_noise, size: 0.25, color2: [90, 80, 70], scale: 0.05}}
