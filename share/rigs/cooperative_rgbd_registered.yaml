# The cooperative robots' RGB-D camera (cooperative_rgbd.yaml) as a recording gives it once its
# depth is registered to the colour image, pixel for pixel (the TUM RGB-D benchmark's layout:
# io.tum_rgbd names its cameras rgb and depth): both are the colour camera rgb1, same intrinsics,
# same pose. Used by pipelines/cooperative/two-robots-tum.yaml (frames and depth.at_detections).
name: cooperative-rgbd-registered
description: colour camera and its registered depth, one camera model twice (TUM layout names)
rig:
  cameras:
    - name: rgb
      intrinsics: {fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}
      pose: {position: [0.19, 0, 0]}
    - name: depth
      intrinsics: {fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}
      pose: {position: [0.19, 0, 0]}
