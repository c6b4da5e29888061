# three-robots.yaml with robot 2 rocking in the waves: roll 7.8 deg and pitch 5.1 deg amplitudes
# (the paper's largest offsets, its Fig. 13) over a 3 s period, on top of its turn. The full
# attitude of robot 2's IMU goes into the chain. three-robots-tilted-planar.yaml is this run with
# the paper's Assumption I (roll = pitch = 0): the difference is what the planar assumption costs.
#   visionpipe compare pipelines/cooperative/three-robots.yaml pipelines/cooperative/three-robots-tilted.yaml \
#       pipelines/cooperative/three-robots-tilted-planar.yaml --report out/three-robots-compare
# Figures: in three-robots.yaml's header.
extends: three-robots.yaml
name: cooperative-three-robots-tilted
description: three-robot chain with robot 2 rolling and pitching (7.8 / 5.1 deg); full IMU attitude
nodes:
  - id: scene1
    params: {wobble_object: robot2, wobble_deg: [7.8, 5.1, 0], wobble_period_s: 3}
  - id: scene2
    params: {wobble_object: robot2, wobble_deg: [7.8, 5.1, 0], wobble_period_s: 3}
