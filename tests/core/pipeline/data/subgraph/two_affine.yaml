name: two-affine
description: four affine instances from one file (for_each), one of them nested (test fixture)
nodes:
  - {id: x, stage: test.counter, params: {count: 3, start: 1}}
  - {id: y, stage: test.counter, params: {count: 3, start: 100, step: 0}}
  - id: pair
    subgraph: affine.yaml
    inputs: {y: y.value}
    for_each:
      - {params: {factor: 2}, inputs: {x: x.value}}
      - {params: {factor: 10}, inputs: {x: x.value}}
  - id: nested
    subgraph: nested.yaml
    inputs: {x: pair1.result}
  - {id: record, stage: test.record, inputs: {in: nested.result}}
