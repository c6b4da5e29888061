# A rig file for the frames-from-a-rig test: a camera with no pose (at the body origin) and one
# posed without a position.
rig:
  cameras:
    - name: rgb
    - name: tof
      pose: {yaw_deg: 90}
