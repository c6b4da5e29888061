subgraph:
  inputs: [x]
  outputs: {result: inner.result}
nodes:
  - {id: zero, stage: test.counter, params: {count: 3, start: 0, step: 0}}
  - id: inner
    subgraph: affine.yaml
    params: {factor: 3}
    inputs: {x: input.x, y: zero.value}
