# A variant of image-sequence.yaml: everything inherited, only the resize node changes (a quarter
# of the size instead of half).
name: image-sequence-small
description: image-sequence.yaml at a quarter of the original size.
extends: image-sequence.yaml
nodes:
  - id: resize
    params: {scale: 0.25}
