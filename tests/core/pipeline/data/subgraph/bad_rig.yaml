# A rig file with three mistakes (test fixture): a camera named twice, a pair of an unknown camera,
# a pair of one camera.
rig:
  cameras:
    - {name: a}
    - {name: a}
    - {name: b}
  stereo_pairs:
    - {left: a, right: bb}
    - {left: b, right: b}
