# frames_test: uses subgraph_with_frames.yaml.
nodes:
  - id: cam
    stage: test.camera
    params: {pattern: "*.png"}
  - id: part
    subgraph: subgraph_with_frames.yaml
    inputs: {image: cam.image}
