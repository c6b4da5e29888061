# The four-pair benchmark's scene: rig_640x480.yaml and one textured 300 mm target 1.5 m in front
# of each pair (the test scene tests/pipelines/panoramic/four_targets.yaml at 640 x 480), two frames
# (rendered once, replayed by the benchmark).
name: panoramic-pairs-bench
fps: 10
frames: 2
seed: 2
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
rig:
  file: rig_640x480.yaml
  pose: {position: [0, 0, 0.30]}
objects:
  - name: target0
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [[1.5, 0, 0.15], [1.5, 0.05, 0.15]]}
    material: {color: [235, 235, 240], texture: {type: noise, color2: [120, 120, 140], scale: 0.03, octaves: 3}}
  - name: target1
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [[0, 1.5, 0.15], [-0.05, 1.5, 0.15]]}
    material: {color: [235, 235, 240], texture: {type: noise, color2: [120, 120, 140], scale: 0.03, octaves: 3}}
  - name: target2
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [[-1.5, 0, 0.15], [-1.5, -0.05, 0.15]]}
    material: {color: [235, 235, 240], texture: {type: noise, color2: [120, 120, 140], scale: 0.03, octaves: 3}}
  - name: target3
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [[0, -1.5, 0.15], [0.05, -1.5, 0.15]]}
    material: {color: [235, 235, 240], texture: {type: noise, color2: [120, 120, 140], scale: 0.03, octaves: 3}}
  - name: floor
    type: plane
    material: {color: [140, 120, 100], texture: {type: checker_noise, size: 0.25, color2: [90, 80, 70], scale: 0.05}}
