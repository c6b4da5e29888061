name: over-rig
description: one affine instance per stereo pair of rig.yaml (test fixture)
nodes:
  - {id: x, stage: test.counter, params: {count: 3, start: 1}}
  - {id: y, stage: test.counter, params: {count: 3, start: 100, step: 0}}
  - id: pair
    subgraph: affine.yaml
    inputs: {y: y.value}
    for_each:
      rig: rig.yaml
      each:
        params: {factor: $right, label: $name-$left_name-$right_name-$pair}
        inputs: {x: x.value}
