# The panoramic robot's four pairs (pairs.yaml) on land and under water, land -> water -> land: the
# body's pressure reading selects the runtime profile (README "Runtime profiles"), and with it the
# calibration every pair rectifies with. share/scenes/panoramic_amphibious.yaml: the robot floats
# with its cameras above the surface, dives to 0.9 m at 3-5 s, stays down until 11 s and surfaces
# at 11-13 s; four target robots swim with it, one in front of each pair. Under water each camera
# sees through a flat port (the rays bend: a radial distortion, 130 deg across in air become 86 deg) and
# the water's attenuation; share/rigs/panoramic_pair_underwater.yaml is that camera model (the
# rational distortion model fitted to Snell's law, 0.0005 px).
#
# The pressure is the scene's own stream (scene.pressure, bar): 25 readings a second, 1 mbar of
# noise, beside the 10 images a second. Above 1.02 bar (7 cm deep: 6.7 sigma of the noise above
# the surface's 1.013) the profile is `underwater`; back under 1.015 bar it is `land` again. The
# reading of time t applies to the images stamped after t.
#
# Expected, and measured (tests/pipelines/panoramic/panoramic_positions_test.cpp; the dive alone in
# panoramic_pipeline_test.cpp): two switches,
# land -> underwater while diving and back while surfacing. The sensor knows the depth a little
# late (7 cm of water at 0.6 m/s, plus one reading): one image while diving (3.6 s, the cameras
# 6 cm under) is still rectified with the land calibration; its error is large and counted. The
# figures per pair, in the air, under water and at the crossings, are in the README's pipelines table.
#
# Run: visionpipe run pipelines/panoramic/land_underwater.yaml --output out/panoramic-amphibious
name: panoramic-land-underwater
description: four stereo pairs, land -> water -> land, the calibration chosen by the body's pressure reading
extends: pairs.yaml
nodes:
  - id: scene
    params: {scene: ../../share/scenes/panoramic_amphibious.yaml}
  - id: pair   # target k is pair k's
    for_each:
      rig: ../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, frame: $left_name, target: $pair}
        inputs: {left: scene.image.$left, right: scene.image.$right, boxes: scene.boxes.$left}

profiles:
  default: land
  select: {from: scene.pressure, threshold: 1.02, hysteresis: 0.005, above: underwater, below: land}
  land: {}   # the pairs' own calibration (share/rigs/panoramic_pair.yaml, from the rig)
  # The flat port's camera model, rectified at its paraxial focal length (1.333 x 200 px): the
  # rectified view then holds the port's whole 86 deg field (alpha would crop it to 686 px).
  underwater:
    pair0/rectify.calibration: ../../share/rigs/panoramic_pair_underwater.yaml
    pair1/rectify.calibration: ../../share/rigs/panoramic_pair_underwater.yaml
    pair2/rectify.calibration: ../../share/rigs/panoramic_pair_underwater.yaml
    pair3/rectify.calibration: ../../share/rigs/panoramic_pair_underwater.yaml
    pair0/rectify.rectified_focal_px: 266.6
    pair1/rectify.rectified_focal_px: 266.6
    pair2/rectify.rectified_focal_px: 266.6
    pair3/rectify.rectified_focal_px: 266.6
