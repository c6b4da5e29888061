# The default pipeline: Canny edges and intensity statistics of OpenCV's Megamind.avi sample
# (270 frames, 720x528, installed by Debian's opencv-doc package).
#
#   video -> gray -> edges -> save_edges      (every 50th edge map, into <output>/edges/)
#                 \-> stats -> frame_metrics  (one row per frame, <output>/frame_metrics.csv)
#
# Run: build/bin/visionpipe run pipelines/demo/video-edges.yaml --output out/video-edges
name: video-edges
description: >
  Reads Megamind.avi, converts it to gray, then in two parallel branches detects Canny edges
  (saving every 50th edge map as PNG) and measures the intensity of every frame (a CSV table).
nodes:
  - id: video
    stage: io.video
    params:
      path: /usr/share/doc/opencv-doc/examples/data/Megamind.avi
      camera: megamind

  - id: gray
    stage: image.convert
    params: {to: gray}
    inputs: {image: video.image}

  - id: edges
    stage: image.canny
    params: {low_threshold: 50, high_threshold: 150, aperture_size: 3}
    inputs: {image: gray.image}

  - id: save_edges
    stage: io.image_writer
    params: {directory: edges, filename: "edges_{index:06}.png", every: 50}
    inputs: {image: edges.image}

  - id: stats
    stage: image.statistics
    inputs: {image: gray.image}

  - id: frame_metrics
    stage: io.metrics_writer
    params: {path: frame_metrics.csv, format: csv}
    inputs: {metrics: stats.metrics}
