extends: ../stereo/base.yaml
nodes:
  - id: mach
    params: {block_size: 21}
