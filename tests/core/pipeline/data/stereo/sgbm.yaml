# Swapping BM for SGBM is one line.
extends: base.yaml
name: stereo-sgbm
nodes:
  - {id: match, stage: stereo.sgbm}
