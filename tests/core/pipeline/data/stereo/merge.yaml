extends: base.yaml
nodes:
  - id: match
    params: {block_size: 21}
