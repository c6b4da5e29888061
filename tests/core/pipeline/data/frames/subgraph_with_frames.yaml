# frames_test: a subgraph that tries to declare frames (only a top-level pipeline does).
subgraph:
  inputs: [image]
frames:
  - {child: camera, parent: body}
nodes:
  - id: filter
    stage: test.filter
    inputs: {image: input.image}
