# A rig file for the frames-from-a-rig test: two fixed cameras.
rig:
  cameras:
    - name: front
      pose: {position: [0.1, 0.05, 0]}
    - name: left
      pose: {position: [0, 0.1, 0], yaw_deg: 90, pitch_deg: 30}
