name: affine
description: factor * x + y, as a subgraph (test fixture)
subgraph:
  inputs: [x, y]
  params: {factor: null, label: none}
  outputs: {result: add.sum}
nodes:
  - id: scale
    stage: test.scale
    params: {factor: $factor}
    inputs: {in: input.x}
  - id: add
    stage: test.add
    inputs: {a: scale.out, b: input.y}
