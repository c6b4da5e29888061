# A rig file (sim.scene's rig layout) for the for_each-over-a-rig tests: three cameras, two pairs.
name: test-rig
rig:
  cameras:
    - {name: a, intrinsics: {fx: 1, fy: 1, cx: 0, cy: 0, width: 4, height: 4}}
    - {name: b, intrinsics: {fx: 1, fy: 1, cx: 0, cy: 0, width: 4, height: 4}}
    - {name: c, intrinsics: {fx: 1, fy: 1, cx: 0, cy: 0, width: 4, height: 4}}
  stereo_pairs:
    - {name: front, left: a, right: b, calibration: calib/front.yaml}
    - {left: b, right: c}
