# panoramic_formation.yaml's left cameras of pairs I and II alone (the held-back frames of the
# formation's targets for the detector comparison, pipelines/panoramic/detector-net.yaml and
# detector-test-data.yaml): the same pixels as the run's pair0_left (camera 0 here: robot 0 in all
# 40 frames) and pair1_left (camera 1: robot 1, the bluer look), four times faster to render. The
# training positions (panoramic_formation_train.yaml) are drawn at random with seeds 51-54.
name: panoramic-formation-cam0
description: the left cameras of pairs I and II of the panoramic rig; two target robots moving apart
fps: 10
frames: 40
seed: 5
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
rig:                               # pair0_left and pair1_left of ../rigs/panoramic.yaml alone
  cameras:
    - name: pair0_left
      intrinsics: &panoramic {fx: 200, fy: 200, cx: 428.5, cy: 199.5, width: 858, height: 400}
      pose: {position: [0.100000, 0.050000, 0], yaw_deg: 0}
    - name: pair1_left
      intrinsics: *panoramic
      pose: {position: [-0.050000, 0.100000, 0], yaw_deg: 90}
  pose: {position: [0, 0, 0.30]}
objects:
  - name: robot0
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [{position: [1.30, -0.25, 0.15], t: 0}, {position: [1.70, 0.20, 0.15], t: 3.9}]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: robot1
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [{position: [0.25, 1.30, 0.15], t: 0}, {position: [-0.30, 1.75, 0.15], t: 3.9}]}
    material:
      color: [225, 230, 235]
      texture: {type: noise, color2: [160, 165, 180], scale: 0.035, octaves: 3}
  - name: floor
    type: plane
    material:
      color: [160, 150, 135]
      texture: {type: checker_noise, size: 0.25, color2: [110, 105, 95], scale: 0.03, amount: 0.4}
  - name: wall_front
    type: plane
    pose: {position: [4, 0, 0], pitch_deg: -90}
    material:
      color: [200, 195, 185]
      texture: {type: noise, color2: [70, 75, 95], scale: 0.08, octaves: 4}
  - name: wall_back
    type: plane
    pose: {position: [-4, 0, 0], pitch_deg: 90}
    material:
      color: [200, 195, 185]
      texture: {type: noise, color2: [70, 75, 95], scale: 0.08, octaves: 4}
  - name: wall_left
    type: plane
    pose: {position: [0, 4, 0], roll_deg: 90}
    material:
      color: [200, 195, 185]
      texture: {type: noise, color2: [70, 75, 95], scale: 0.08, octaves: 4}
  - name: wall_right
    type: plane
    pose: {position: [0, -4, 0], roll_deg: -90}
    material:
      color: [200, 195, 185]
      texture: {type: noise, color2: [70, 75, 95], scale: 0.08, octaves: 4}
