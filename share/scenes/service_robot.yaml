# Scenario 4 — service robot: a room (5 m x 4 m, 2.8 m high) with a ceiling camera looking straight
# down; a robot (cylindrical base, spherical head with a red mark on top) drives to a table; on the
# table a rectangular plate (30 x 20 cm, turned 12 deg about the vertical) carries a green mark. A
# stereo pair on the robot's head looks down at the table.
# The rig body is the robot (x forward, z up, origin on the floor).
name: service-robot
description: ceiling camera over a room, robot with a head mark and a head stereo pair, table with a marked plate
fps: 10
frames: 50
seed: 4
background: [230, 230, 230]
light: {direction: [0.2, 0.3, 0.93], ambient: 0.45, diffuse: 0.55}
rig:
  trajectory:
    type: waypoints
    points:
      - {t: 0, position: [1.0, 1.0, 0], yaw_deg: 30}
      - {t: 4, position: [2.2, 2.0, 0], yaw_deg: 0}
  cameras:
    - name: head_left
      intrinsics: &head {fx: 500, fy: 500, cx: 319.5, cy: 239.5, width: 640, height: 480}
      pose: {position: [0.13, 0.06, 1.20], pitch_deg: 30}   # 30 deg down, towards the table
    - name: head_right
      intrinsics: *head
      pose: {position: [0.13, -0.06, 1.20], pitch_deg: 30}
    - name: ceiling
      mount: world
      intrinsics: {fx: 320, fy: 320, cx: 319.5, cy: 239.5, width: 640, height: 480}
      pose: {position: [2.5, 2.0, 2.75], look_at: [2.5, 2.0, 0], up: [1, 0, 0]}   # image top = room +x
  stereo_pairs:
    - {left: head_left, right: head_right}
objects:
  - name: robot_base
    type: cylinder
    radius: 0.25
    height: 1.0
    mount: body
    pose: {position: [0, 0, 0.5]}
    material:
      color: [90, 95, 110]
      texture: {type: noise, color2: [50, 55, 65], scale: 0.05, octaves: 2}
  - name: robot_head
    type: sphere
    radius: 0.15
    mount: body
    pose: {position: [0, 0, 1.12]}
    material: {color: [235, 235, 235]}
  - name: head_mark                       # the coloured mark seen by the ceiling camera
    type: cylinder
    radius: 0.05
    height: 0.01
    mount: robot_head
    pose: {position: [0, 0, 0.148]}
    material: {color: [230, 20, 20], lit: false}
  - name: table_top
    type: box
    size: [0.8, 1.2, 0.04]
    pose: {position: [3.4, 2.0, 0.73]}
    material:
      color: [170, 120, 75]
      texture: {type: noise, color2: [120, 80, 45], scale: 0.03, octaves: 4}
  - {name: table_leg_1, type: box, size: [0.05, 0.05, 0.71], pose: {position: [3.05, 1.45, 0.355]}, target: false, material: {color: [60, 45, 30]}}
  - {name: table_leg_2, type: box, size: [0.05, 0.05, 0.71], pose: {position: [3.75, 1.45, 0.355]}, target: false, material: {color: [60, 45, 30]}}
  - {name: table_leg_3, type: box, size: [0.05, 0.05, 0.71], pose: {position: [3.05, 2.55, 0.355]}, target: false, material: {color: [60, 45, 30]}}
  - {name: table_leg_4, type: box, size: [0.05, 0.05, 0.71], pose: {position: [3.75, 2.55, 0.355]}, target: false, material: {color: [60, 45, 30]}}
  - name: plate                           # rectangular, turned 12 deg: it has an angle to measure
    type: box
    size: [0.30, 0.20, 0.015]
    pose: {position: [3.2, 2.0, 0.7575], yaw_deg: 12}
    material: {color: [245, 245, 250]}
  - name: plate_mark
    type: cylinder
    radius: 0.03
    height: 0.002
    mount: plate
    pose: {position: [0, 0, 0.0085]}
    material: {color: [20, 200, 40], lit: false}
  - name: floor
    type: plane
    material:
      color: [185, 160, 125]
      texture: {type: checker_noise, size: 0.3, color2: [150, 125, 95], scale: 0.02, amount: 0.3}
  - name: ceiling_plane
    type: plane
    pose: {position: [2.5, 2.0, 2.8], roll_deg: 180}
    material: {color: [245, 245, 240]}
  - {name: wall_north, type: plane, pose: {position: [5, 2, 0], pitch_deg: -90}, material: &room_wall {color: [220, 215, 200], texture: {type: noise, color2: [150, 145, 135], scale: 0.05, octaves: 4}}}
  - {name: wall_south, type: plane, pose: {position: [0, 2, 0], pitch_deg: 90}, material: *room_wall}
  - {name: wall_west, type: plane, pose: {position: [2.5, 4, 0], roll_deg: 90}, material: *room_wall}
  - {name: wall_east, type: plane, pose: {position: [2.5, 0, 0], roll_deg: -90}, material: *room_wall}
