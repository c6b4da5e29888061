# A publisher and a subscriber pipeline, one process each, exchanging packets over Eclipse Cyclone
# DDS on the loopback interface only (share/transport/loopback.xml). The subscriber's
# positions_received.csv equals the publisher's positions_sent.csv (tests/plugins/transport).
#
# Run: visionpipe launch pipelines/transport/loopback.yaml --output out/loopback
#      (out/loopback/publisher/, out/loopback/subscriber/: each pipeline's files and metrics.json)
group: transport-loopback
description: loopback_publisher.yaml and loopback_subscriber.yaml in two processes
environment:
  CYCLONEDDS_URI: file://$GROUP_DIR/../../share/transport/loopback.xml
pipelines:
  - name: subscriber
    pipeline: loopback_subscriber.yaml
  - name: publisher
    pipeline: loopback_publisher.yaml
