name: variables-uses-subgraph
description: a pipeline whose subgraph reads its variable (test fixture)
vars:
  factor: 3
nodes:
  - {id: x, stage: test.counter, params: {count: 2, start: 1}}
  - {id: pair, subgraph: scaled.yaml, inputs: {x: x.value}}
  - {id: record, stage: test.record, inputs: {in: pair.result}}
