# The panoramic robot's four pairs (pairs.yaml) on land and under water: a pressure reading
# selects the runtime profile (README "Runtime profiles"). Above 1.02 bar the robot is under water
# and every pair triangulates with its underwater calibration (share/rigs/panoramic_pair_underwater.yaml:
# the focal length behind a flat port, 1.333 times that in air) and a stricter SGBM uniqueness
# (turbid water makes more false matches); back under 1.00 bar it is on land again. The 0.02 bar
# hysteresis is four times the sensor's noise, so the profile does not flap while the pressure
# sits at the threshold.
#
# The pressure here is sim.signal at the scene's 10 Hz (reading k is stamped like image k):
# 1.013 bar (the surface) until frame 60, then a 40-frame ramp to 1.25 bar (2.4 m deep), noise
# 0.005 bar; the profile is `underwater` from the image after the reading that crosses 1.02 bar.
# sim.scene renders in air: on these images the underwater calibration is wrong by design (the
# errors of pair<k>/evaluate grow once it applies), which is what shows that the switch reached
# the triangulation.
name: panoramic-land-underwater
description: four stereo pairs, land and underwater calibrations chosen by a pressure reading
extends: pairs.yaml
nodes:
  - id: pressure
    stage: sim.signal
    params: {start: 1.013, end: 1.25, change_frame: 60, ramp_frames: 40, noise_sigma: 0.005, seed: 7,
             unit: bar, count: 160, rate_hz: 10}

profiles:
  default: land
  select: {from: pressure.value, threshold: 1.02, hysteresis: 0.02, above: underwater, below: land}
  land: {}   # the pairs' own calibration (share/rigs/panoramic_pair.yaml, from the rig) and SGBM settings
  underwater:
    pair0/calibration.calibration: ../../share/rigs/panoramic_pair_underwater.yaml
    pair1/calibration.calibration: ../../share/rigs/panoramic_pair_underwater.yaml
    pair2/calibration.calibration: ../../share/rigs/panoramic_pair_underwater.yaml
    pair3/calibration.calibration: ../../share/rigs/panoramic_pair_underwater.yaml
    pair0/match.uniqueness_ratio: 20
    pair1/match.uniqueness_ratio: 20
    pair2/match.uniqueness_ratio: 20
    pair3/match.uniqueness_ratio: 20
