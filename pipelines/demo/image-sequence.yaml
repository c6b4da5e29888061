# Canny edges on an image sequence: the 13 chessboard views left01.jpg ... left14.jpg of OpenCV's
# samples (640x480; installed by Debian's opencv-doc package), read in natural order and halved.
# The glob takes the two-digit names only, so the unrelated left.jpg stays out.
#
#   camera -> resize -> gray -> edges -> save_edges     (<output>/edges/left_000000.png ...)
#                            \-> stats -> frame_metrics (<output>/frame_metrics.json)
#
# Run: build/bin/visionpipe run pipelines/demo/image-sequence.yaml --output out/image-sequence
# See image-sequence-small.yaml for a variant that changes only the scale.
name: image-sequence
description: >
  Reads OpenCV's left01..left14 chessboard images, halves them, and writes their Canny edge maps
  and per-image intensity statistics.
nodes:
  - id: camera
    stage: io.image_sequence
    params:
      pattern: "/usr/share/doc/opencv-doc/examples/data/left[0-9][0-9].jpg"
      camera: left
      fps: 1

  - id: resize
    stage: image.resize
    params: {scale: 0.5, interpolation: area}
    inputs: {image: camera.image}

  - id: gray
    stage: image.convert
    params: {to: gray}
    inputs: {image: resize.image}

  - id: edges
    stage: image.canny
    params: {low_threshold: 80, high_threshold: 200}
    inputs: {image: gray.image}

  - id: save_edges
    stage: io.image_writer
    params: {directory: edges, filename: "{camera}_{index:06}.png"}
    inputs: {image: edges.image}

  - id: stats
    stage: image.statistics
    inputs: {image: gray.image}

  - id: frame_metrics
    stage: io.metrics_writer
    params: {path: frame_metrics.json, format: json}
    inputs: {metrics: stats.metrics}
