# The real RoboCup ball frames (${data}/detect/robocup_msl_ball, class 0 = ball) written as the
# detector network's training set for share/training/train_detector.py, split EXACTLY as the HOG,
# HOG + CN and HSV ball pipelines split them: io.labelled_images with split_fraction 0.25 and
# split_seed 1 (a hash of seed and file path), one frame without a label file skipped, so 'train'
# is the 341 frames pipelines/cooperative/ball-frames-train-*.yaml train on and 'test' the 114
# frames (109 balls) that ball-frames-detector-*.yaml, ball-hsv.yaml and ball-net.yaml score.
# Written as PPM (io.labelled_image_writer, layout frames: <output>/<part>/000000.ppm + .txt,
# list.txt, obj.names), because the training script reads images with numpy alone (no JPEG
# decoder beside Debian's python3-torch); the pixels are OpenCV's decoding of the JPEGs, the same
# ones detect.dnn sees in ball-net.yaml. Nothing is copied into the repository: write under out/.
#
#   frames (io.labelled_images, classes [0], split_part ${part}) -> save (io.labelled_image_writer)
#
#   build/bin/visionpipe run pipelines/detect/ball-net-data.yaml --output out/detect/ball-net-data
#   build/bin/visionpipe run pipelines/detect/ball-net-data.yaml --var part=test --output out/detect/ball-net-data
#   /usr/bin/python3 share/training/train_detector.py --train out/detect/ball-net-data/train \
#       --test out/detect/ball-net-data/test --output out/detect/ball-net-model --name robocup-ball-net \
#       --class-name ball --input-width 608 --input-height 800 --anchor 16 --train-crop 256 \
#       --empty-fraction 1 --threads 1 ...   (the exact command: share/models/robocup-ball-net.json)
name: detect-ball-net-data
description: >
  Writes the real RoboCup ball frames' training (or held-back) part as a PPM + YOLO label set for
  the detector network's training script, with the HOG+CN pipelines' split.
vars:
  part: train
nodes:
  - id: frames
    stage: io.labelled_images
    params:
      frames: ${data}/detect/robocup_msl_ball/images
      recursive: true
      names: ${data}/detect/robocup_msl_ball/obj.names
      classes: [0]
      missing_labels: skip
      split_fraction: 0.25
      split_seed: 1
      split_part: "${part}"
  - id: save
    stage: io.labelled_image_writer
    params: {directory: "${part}", filename: "{index:06}.ppm", names: [ball]}
    inputs: {image: frames.image, truth: frames.truth}
