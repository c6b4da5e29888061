name: orphan
extends: nowhere.yaml
nodes: []
