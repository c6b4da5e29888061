# Service-robot paper, Table 2 (runs from random, unknown start positions, success, accuracy):
# hierarchical.yaml with the robot's first waypoint drawn at random, +-0.6 m along x, +-0.8 m
# along y around (1.0, 1.0) and +-30 deg of yaw around 30 deg (sim.scene and sim.odometry draw the
# same start from the same seed, start_jitter.hpp; so every seed here is one value), the rest of the
# path to the table unchanged. One run is one start; the table comes from sweep's repeats, each
# setting every `seed` to S + r:
#
#   build/bin/visionpipe sweep pipelines/service-robot/random-starts.yaml --over scene.start_yaw_jitter_deg=30 \
#       --with odometry.start_yaw_jitter_deg=30 --repeat 60 --jobs 2 --threads 1 --report out/service-robot/table2
#
# summary.csv then holds, over the 60 runs: precise_error.success (its mean is the success rate:
# every precise frame within the paper's 2 cm, nothing missed, the hand-over made), the precise and
# coarse errors' means and maxima, and profile switches (to_goal / gate counts).
name: service-robot-random-starts
description: >
  The hierarchical coarse -> precise localization from a random start (one per seed), for the
  paper's Table 2 over sweep repeats.
extends: hierarchical.yaml
nodes:
  - id: scene
    params: {seed: 1, start_jitter_m: [0.6, 0.8, 0], start_yaw_jitter_deg: 30}
  - id: odometry
    params: {seed: 1, start_jitter_m: [0.6, 0.8, 0], start_yaw_jitter_deg: 30}
