# three-robots.yaml as three processes, one per robot, exchanging positions over Eclipse Cyclone
# DDS on the loopback interface (share/transport/loopback.xml): robot 1 -> robot 2 -> robot 3
# (three-robots-robot{1,2,3}.yaml). Each robot scores what it can: robot 1 scores robot 2, robot 2
# scores robots 1 and 3, robot 3 scores itself; the figures equal the single process's
# (tests/pipelines/cooperative/three_robots_test.cpp).
#
# Run: visionpipe launch pipelines/cooperative/three-robots-processes.yaml --output out/three-processes
#      (out/three-processes/robot1/, robot2/, robot3/: each process's files and metrics.json)
group: cooperative-three-robots-processes
description: the three-robot chain, one process per robot, positions over DDS
environment:
  CYCLONEDDS_URI: file://$GROUP_DIR/../../share/transport/loopback.xml
pipelines:
  - name: robot3
    pipeline: three-robots-robot3.yaml
  - name: robot2
    pipeline: three-robots-robot2.yaml
  - name: robot1
    pipeline: three-robots-robot1.yaml
