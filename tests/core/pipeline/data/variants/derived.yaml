# A variant in another folder: its own values resolve here, inherited ones beside the base.
extends: ../stereo/base.yaml
nodes:
  - id: rectify
    params: {calibration: calib/other.yml}
