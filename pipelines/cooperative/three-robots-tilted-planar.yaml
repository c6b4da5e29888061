# three-robots-tilted.yaml under the paper's Assumption I: robot 2's orientation is its IMU's yaw
# alone (imu.attitude planar: roll = pitch = 0) while it rolls and pitches by up to 7.8 / 5.1 deg.
# Figures: in three-robots.yaml's header.
extends: three-robots-tilted.yaml
name: cooperative-three-robots-tilted-planar
description: three-robot chain with robot 2 tilting, its attitude taken as yaw only (roll = pitch = 0)
nodes:
  - id: attitude2
    params: {planar: true}
