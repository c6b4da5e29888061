extends: base.yaml
remove: [view]
nodes:
  - id: save
    stage: test.writer
    inputs: {image: rectify.left}
