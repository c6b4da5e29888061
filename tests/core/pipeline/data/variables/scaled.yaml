name: variables-subgraph
description: a subgraph file that uses the pipeline's variable and a literal $${ (test fixture)
subgraph:
  inputs: [x]
  params: {label: none}
  outputs: {result: scale.out}
nodes:
  - id: scale
    stage: test.scale
    params: {factor: "${factor}"}
    inputs: {in: input.x}
