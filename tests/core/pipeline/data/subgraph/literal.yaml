name: literal
description: a subgraph whose parameter is written in its file, shared by its instances (test fixture)
subgraph:
  inputs: [x]
  outputs: {result: scale.out}
nodes:
  - id: scale
    stage: test.scale
    params: {factor: 3}
    inputs: {in: input.x}
