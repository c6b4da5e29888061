name: two-literal
description: two instances of literal.yaml (test fixture for --set on one instance)
nodes:
  - {id: x, stage: test.counter, params: {count: 3, start: 1}}
  - id: pair
    subgraph: literal.yaml
    inputs: {x: x.value}
    for_each: [{}, {}]
