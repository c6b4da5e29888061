extends: loop_b.yaml
