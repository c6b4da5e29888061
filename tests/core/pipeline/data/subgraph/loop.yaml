subgraph: {inputs: []}
nodes:
  - {id: again, subgraph: loop.yaml}
