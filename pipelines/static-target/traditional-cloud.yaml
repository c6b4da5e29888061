# The traditional method plus a coloured PLY point cloud of the first frame's full-image SGBM
# disparity (reprojected with the rectified Q), for looking at the scene in MeshLab/CloudCompare.
# Run: visionpipe run pipelines/static-target/traditional-cloud.yaml --frames 1 --output out/cloud
extends: traditional.yaml
name: static-target-traditional-cloud
description: Full-image SGBM and triangulation, plus the reprojected point cloud of every 10th frame as PLY (within 3 m).
nodes:
  - id: cloud
    stage: io.points_writer
    params: {directory: clouds, every: 10, max_depth: 3.0}
    inputs: {disparity: match.disparity, geometry: rectify.geometry, image: rectify.left}
