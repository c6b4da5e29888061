name: stereo-bm
description: block matching on a rectified pair
nodes:
  - id: left
    stage: test.camera
    params: {pattern: images/left/*.png}
  - id: right
    stage: test.camera
    params: {pattern: images/right/*.png}
  - id: rectify
    stage: test.rectify
    params: {calibration: calib/stereo.yml}
    inputs: {left: left.image, right: right.image}
  - id: match
    stage: stereo.bm
    params: {num_disparities: 64, block_size: 15}
    inputs: {left: rectify.left, right: rectify.right}
  - id: view
    stage: test.recorder
    inputs: {in: match.disparity}
