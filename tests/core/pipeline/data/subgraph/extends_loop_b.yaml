extends: extends_loop_a.yaml
nodes: []
