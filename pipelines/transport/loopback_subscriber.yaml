# The subscribing half of pipelines/transport/loopback.yaml: the positions and images another
# process publishes on loopback/positions and loopback/images, each with its publisher's
# timestamp; the positions written as received, the images' intensity statistics per frame.
# transport.subscribe's metrics (received_count, lost_count, late_count, publishers_lost_count)
# land in metrics.json.
name: transport-loopback-subscriber
description: positions and images received over DDS, written to positions_received.csv and image_statistics.csv
nodes:
  - id: receive_positions
    stage: transport.subscribe
    params: {topic: loopback/positions, type: points3d}
  - id: receive_images
    stage: transport.subscribe
    params: {topic: loopback/images, type: image}
  - id: positions
    stage: io.positions_writer
    params: {path: positions_received.csv}
    inputs: {points: receive_positions.packets}
  - id: stats
    stage: image.statistics
    inputs: {image: receive_images.packets}
  - id: image_statistics
    stage: io.metrics_writer
    params: {path: image_statistics.csv}
    inputs: {metrics: stats.metrics}
