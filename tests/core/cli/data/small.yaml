# Four 16x16 gray frames through Canny, with per-frame statistics written to a CSV.
name: cli-small
description: tiny pipeline for the CLI tests
nodes:
  - id: camera
    stage: io.image_sequence
    params: {pattern: frames/*.pgm, color: gray}
  - id: edges
    stage: image.canny
    params: {low_threshold: 20, high_threshold: 60}
    inputs: {image: camera.image}
  - id: stats
    stage: image.statistics
    inputs: {image: edges.image}
  - id: table
    stage: io.metrics_writer
    params: {path: per_frame.csv}
    inputs: {metrics: stats.metrics}
