subgraph:
  inputs: [x]
  params: {factor: 1}
  outputs: {result: scale.out}
nodes:
  - id: scale
    stage: test.scale
    params: {factor: $factr}
    inputs: {in: outside.value}
