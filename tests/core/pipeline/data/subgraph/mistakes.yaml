nodes:
  - {id: x, stage: test.counter, params: {count: 3}}
  - id: a
    subgraph: affine.yaml
    params: {factr: 2}
    inputs: {x: x.value, z: x.value}
  - {id: record, stage: test.record, inputs: {in: a.reslt}}
