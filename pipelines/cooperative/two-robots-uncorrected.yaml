# two-robots.yaml without the underwater depth correction (a = 1, b = 0): what the fitted
# correction is worth. Measured: mean error 61.8 mm, max 132 mm (corrected: 1.46 mm, 2.26 mm).
extends: two-robots.yaml
name: cooperative-two-robots-uncorrected
description: two-robot localisation with the raw underwater depth (no linear correction)
nodes:
  - id: correct
    params: {model: ""}
