# The default demo with a util.passthrough spliced in before the writer: forwarding the same image
# packet costs a fraction of a microsecond and copies nothing (see tests/bench/executor_bench.cpp),
# so stages can be spliced in while developing a graph without changing what it computes.
# Run: build/bin/visionpipe run pipelines/demo/passthrough.yaml --output out/passthrough
extends: video-edges.yaml
name: demo-passthrough
description: video-edges.yaml with a pass-through stage spliced between the edge detector and its writer.
nodes:
  - id: splice
    stage: util.passthrough
    inputs: {image: edges.image}
  - id: save_edges
    inputs: {image: splice.image}
