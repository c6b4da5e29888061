# two-robots.yaml with the mean of the window's depths in place of their median, for
#   visionpipe compare pipelines/cooperative/two-robots.yaml pipelines/cooperative/two-robots-mean.yaml \
#                     pipelines/cooperative/two-robots-uncorrected.yaml --report out/two-robots-compare
# Measured: mean error 1.65 mm (median: 1.46 mm); the window holds no outliers on this scene.
extends: two-robots.yaml
name: cooperative-two-robots-mean
description: two-robot localisation, mean depth over each box's window in place of the median
nodes:
  - id: locate
    params: {statistic: mean}
