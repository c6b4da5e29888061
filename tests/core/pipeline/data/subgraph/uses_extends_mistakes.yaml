nodes:
  - {id: x, stage: test.counter, params: {count: 1}}
  - {id: loop, subgraph: extends_loop_a.yaml, inputs: {x: x.value}}
  - {id: removed, subgraph: removes_scale.yaml, params: {factor: 1}, inputs: {x: x.value, y: x.value}}
  - {id: record, stage: test.record, inputs: {in: removed.result}}
