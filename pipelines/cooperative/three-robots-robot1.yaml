# Robot 1's half of three-robots.yaml as its own process (three-robots-processes.yaml): its
# camera and IMU locate robot 2 in the world frame, which it publishes over DDS for robot 2; it
# scores robot 2 itself (it has that truth). The other nodes of three-robots.yaml are removed.
name: cooperative-three-robots-robot1
description: robot 1's process - locates robot 2 in the world and publishes it (cooperative/robot1/located)
extends: three-robots.yaml
remove: [scene2, sensor2, correct2, locate2, attitude2, link2, robot1, robot3]
nodes:
  - id: send
    stage: transport.publish
    params: {topic: cooperative/robot1/located, type: points3d, wait_for_subscribers: 1}
    inputs: {packets: link1.points}
