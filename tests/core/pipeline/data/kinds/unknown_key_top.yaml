name: typo
descripton: the key is misspelt
nodes:
  - id: cam
    stage: test.camera
