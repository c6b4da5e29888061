# Robot 3's process (three-robots-processes.yaml): robot 3 measures nothing in this experiment (the
# paper's robot 3 stays still); it learns its place in robot 1's world from the chain, over DDS
# (cooperative/robot2/located), writes it (robot3_positions.csv) and scores it against the scene's
# truth (the same numbers as three-robots.yaml's node robot3). Its sim.scene renders the scene
# only for the truth: robot 3 carries no camera here.
name: cooperative-three-robots-robot3
description: robot 3's process - its own position from the chain over DDS, written and scored
nodes:
  - id: truth
    stage: sim.scene
    params: {scene: ../../share/scenes/cooperative_three_robots.yaml}
  - id: from_robot2
    stage: transport.subscribe
    params: {topic: cooperative/robot2/located, type: points3d}
  - id: positions
    stage: io.positions_writer
    params: {path: robot3_positions.csv}
    inputs: {points: from_robot2.packets}
  - id: robot3
    stage: eval.position
    params: {log_each_frame: false, truth_ids: [2]}
    inputs: {estimate: from_robot2.packets, truth: truth.positions_world}
