name: uses-affine-twice
description: an instance of a subgraph that extends another (test fixture)
nodes:
  - {id: x, stage: test.counter, params: {count: 3, start: 1}}
  - {id: y, stage: test.counter, params: {count: 3, start: 100, step: 0}}
  - id: twice
    subgraph: affine_twice.yaml
    params: {factor: 2, factor2: 3}
    inputs: {x: x.value, y: y.value}
  - {id: record, stage: test.record, inputs: {in: twice.result}}
