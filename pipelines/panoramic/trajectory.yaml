# The panoramic paper's second experiment (its section IV-B, Fig. 8): the target robot circles the
# robot twice at 1.5 m (share/scenes/panoramic_robot.yaml's frames 80-159, sim.scene first_frame),
# each pair triangulates it while it is in its view (pairs.yaml's chain), and fusion.multi_view
# fuses the pairs that see it at once (their 40 deg overlaps: 130 deg cameras at 90 deg) by
# covariance and tracks it at constant velocity, through the frames no pair measures it in.
#   scene ─ pair0..pair3 (stereo_pair.yaml) ─ pair<k>/to_body ─┬─ pair<k>/evaluate (per pair)
#                                                              └─ fuse (fusion.multi_view) ─ fused_error, track_error, top_view
# Trajectory RMSE (eval.position rmse_mm over the frames each is scored in; the truth in the body
# frame), 80 frames, the target at 2.4 m/s:
#   each pair alone (26 of 80 frames each)   23.6-24.1 mm RMSE, max 44-47 mm, mean NEES 2.8-2.9
#   fused (fuse.fused, 80 of 80 frames)      20.3 mm, max 33.9 mm, mean NEES 3.3 (24 frames seen by two pairs)
#   tracked (fuse.tracks, 79 of 80 frames)   14.6 mm, max 27.4 mm, mean NEES 2.2; one track
# rmse_distance_m: 0.024 per pair, 0.020 fused, 0.015 tracked (Eq. 9; the paper's per pair,
# 0.145-0.194 m, is for random positions: positions.yaml). The 130 deg views overlap by 40 deg, so no
# frame falls between pairs here (coasted_count 0); a box cut by an image's border gives no point
# (geometry.triangulate_disparity border_margin_px), and the tracker carries the target across the
# frames where a pair's view ends. The first tracked frame is missing: a track is output after its
# second update (confirm_hits 2).
# Run: visionpipe run pipelines/panoramic/trajectory.yaml --output out/panoramic-trajectory
#      (top_view.png: measured and true trajectories from above; `visionpipe compare` shows it)
name: panoramic-trajectory
description: the target circling the robot twice, per-pair and fused trajectories (covariance fusion, constant-velocity tracking)
extends: pairs.yaml
nodes:
  - id: scene
    params: {first_frame: 80}
  - id: fuse
    stage: fusion.multi_view
    params: {frame: body}
    inputs: {measurements: [pair0.points_body, pair1.points_body, pair2.points_body, pair3.points_body]}
  - id: fused_error
    stage: eval.position
    params: {match: index, log_each_frame: false}
    inputs: {estimate: fuse.fused, truth: scene.positions_body}
  - id: track_error
    stage: eval.position
    params: {match: index, log_each_frame: false}
    inputs: {estimate: fuse.tracks, truth: scene.positions_body}
  - id: top_view
    stage: eval.top_view
    params: {path: top_view.png}
    inputs: {estimate: fuse.tracks, truth: scene.positions_body}
