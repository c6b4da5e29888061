name: affine-twice
description: affine.yaml with a second scale before the add, through extends (test fixture)
extends: affine.yaml
subgraph:
  params: {factor2: 1}        # one parameter more; the base's stay
nodes:
  - id: scale2                # new: appended
    stage: test.scale
    params: {factor: $factor2}
    inputs: {in: scale.out}
  - id: add                   # inherited: its inputs merged port by port
    inputs: {a: scale2.out}
