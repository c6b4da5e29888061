# The third file is not an image: io.image_sequence fails at frame 2.
name: cli-failing
nodes:
  - id: camera
    stage: io.image_sequence
    params:
      files: [frames/f0.pgm, frames/f1.pgm, broken/not_an_image.pgm, frames/f3.pgm]
      color: gray
  - id: stats
    stage: image.statistics
    inputs: {image: camera.image}
