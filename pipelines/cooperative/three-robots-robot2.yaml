# Robot 2's half of three-robots.yaml as its own process (three-robots-processes.yaml): robot 1's
# measurement of robot 2 arrives over DDS (cooperative/robot1/located) in place of the in-process
# link1; robot 2's camera and IMU do the rest of the chain, score robot 1 and robot 3, and
# publish the chain's positions for robot 3 (cooperative/robot2/located).
name: cooperative-three-robots-robot2
description: robot 2's process - placed by robot 1's measurement (DDS), locates robots 1 and 3, publishes them
extends: three-robots.yaml
remove: [scene1, sensor1, correct1, locate1, attitude1, link1, robot2]
nodes:
  - id: from_robot1
    stage: transport.subscribe
    params: {topic: cooperative/robot1/located, type: points3d}
  - id: link2
    inputs: {observer: from_robot1.packets}
  - id: send
    stage: transport.publish
    params: {topic: cooperative/robot2/located, type: points3d, wait_for_subscribers: 1}
    inputs: {packets: link2.points}
