# land_underwater.yaml (land -> water -> land, the calibration chosen by the body's pressure
# reading) with each pair's box found by the shipped detector network in the pair's left camera
# (stereo_pair_net.yaml: detect.dnn on share/models/panoramic-robot-net.onnx, the best box)
# instead of taken from the renderer: the amphibious run with the paper's whole chain, detector
# included. The runtime profiles switch the detector's score threshold with the calibration (the
# issue's "calibration files and detector thresholds per medium"): 0.3 in the air, 0.4 under water
# (the values the first network was tried at; at them this one finds the target in every frame of
# every pair with no false box). The network learnt these grey targets
# from share/scenes/panoramic_amphibious_train{,_underwater}.yaml (other positions: seeds 31-34,
# 41-44; share/models/README.md).
#
# Measured over the whole run (160 frames):
#            found   in air RMSE   under water RMSE   frame 36 (late switch)   rmse_distance_m (run)
#   pair I   160     25.7 mm       19.2 mm            392 mm                   0.0328
#   pair II  160     18.4 mm       17.7 mm            361 mm                   0.0297
#   pair III 160     18.5 mm       18.8 mm            308 mm                   0.0262
#   pair IV  160     21.8 mm       16.6 mm            284 mm                   0.0245
# With the renderer's boxes (land_underwater.yaml): in air 9.6-11.4 mm, under water 7.5-9.0 mm.
# (3-D error of the target's position in the body frame; in air 70 frames, under water 88; the
# first network, trained on the robot alone, was 1.6-2.3 m off in air: its box on these spheres
# was twice the target's.) Bounds: tests/pipelines/panoramic/panoramic_positions_test.cpp.
# Run: visionpipe run pipelines/panoramic/land_underwater-net.yaml --output out/panoramic-amphibious-net
name: panoramic-land-underwater-net
description: land_underwater.yaml with the trained detector network's boxes, its threshold per medium
extends: land_underwater.yaml
nodes:
  - id: pair   # target k is pair k's
    subgraph: stereo_pair_net.yaml
    for_each:
      rig: ../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, frame: $left_name, target: $pair}
        inputs: {left: scene.image.$left, right: scene.image.$right}

profiles:
  default: land   # the base's (its select is inherited); the schema reads each file alone
  land:
    pair0/detect.score_threshold: 0.3
    pair1/detect.score_threshold: 0.3
    pair2/detect.score_threshold: 0.3
    pair3/detect.score_threshold: 0.3
  underwater:
    pair0/detect.score_threshold: 0.4
    pair1/detect.score_threshold: 0.4
    pair2/detect.score_threshold: 0.4
    pair3/detect.score_threshold: 0.4
