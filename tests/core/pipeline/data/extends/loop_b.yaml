name: b
extends: loop_a.yaml
