# A rig file whose camera moves (a trajectory): no fixed frame on the body (frames-from-a-rig test).
rig:
  cameras:
    - name: fixed
      pose: {position: [0, 0, 0]}
    - name: on_a_stick
      trajectory: {type: waypoints, points: [[0, 0, 0], [0, 0, 1]]}
