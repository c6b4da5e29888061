# small.yaml on an endless stream: the sequence starts again after its last frame.
extends: small.yaml
nodes:
  - id: camera
    params: {loop: true}
