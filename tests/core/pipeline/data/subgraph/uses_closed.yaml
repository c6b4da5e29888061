nodes:
  - {id: x, stage: test.counter, params: {count: 3}}
  - {id: c, subgraph: closed.yaml, inputs: {x: x.value}}
  - {id: loop, subgraph: loop.yaml}
  - {id: gone, subgraph: missing.yaml, inputs: {x: x.value}}
  - {id: record, stage: test.record, inputs: {in: gone.result}}
