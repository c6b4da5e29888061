extends: derived.yaml
description: two levels of extends
nodes:
  - id: match
    stage: stereo.sgbm
    params: {mode: hh}
