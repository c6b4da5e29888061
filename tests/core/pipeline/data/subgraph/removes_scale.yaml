extends: affine.yaml
remove: [scale, nothing]
nodes:
  - id: add
    inputs: {a: input.x}
