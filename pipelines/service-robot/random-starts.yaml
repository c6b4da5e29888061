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
#
# The paper's Table 2 in its form, measured (60 runs, seeds 1-60, 12 min 55 s with --jobs 2 on the
# 2-core machine; the paper's own runs: 60 in its library at 0.15 m/s, "up to +-2 cm"):
#   | runs | successes | coarse error, mean / max | precise error, mean / p99 / max | final position | angle, mean / max |
#   | 60   | 60        | 5.5 / 9.0 mm             | 2.06 / 4.1 / 5.47 mm            | <= 3.2 mm      | 0.14 / 1.54 deg   |
# Per run: one switch coarse -> precise, 18-36 precise frames of 50, 0.74-2.28 m driven. Precise
# frames above 5 mm: 4 of 1419 (runs 5, 9, 34, 57); runs with an angle frame above 1 deg: 5 of 60.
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
