extends: extends_loop_b.yaml
nodes: []
