nodes:
  - id: a
    stage: test.filter
    inputs: {image: b.image}
  - id: b
    stage: test.filter
    inputs: {image: a.image}
