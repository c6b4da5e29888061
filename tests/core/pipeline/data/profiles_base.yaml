# A base with runtime profiles, extended by profiles_test.cpp (the derived file merges its own).
nodes:
  - id: numbers
    stage: test.counter
    params: {count: 3}
  - id: pressure
    stage: test.readings
    params: {values: [1, 2, 3]}
  - id: scale
    stage: test.scale
    inputs: {in: numbers.value}
profiles:
  default: land
  select: {from: pressure.value, threshold: 1.5, above: underwater, below: land}
  land: {}
  underwater: {scale.factor: 3}
