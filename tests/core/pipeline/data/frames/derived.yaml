# frames_test: replaces the base's camera -> body transform, keeps its imu one.
extends: base.yaml
frames:
  - {child: camera, parent: body, translation: [0.3, 0, 0]}
