# Four mistakes at known places (the CLI tests check the line and column of each).
name: cli-broken
nodes:
  - id: camera
    stage: io.image_sequence
    params: {pattern: frames/*.pgm, colour: gray}
  - id: edges
    stage: image.canny
    params:
      aperture_size: 9
    inputs: {image: camera.image}
  - id: stats
    stage: image.statistics
    inputs: {image: edgs.image}
  - id: extra
    stage: image.cany
    inputs: {image: camera.image}
