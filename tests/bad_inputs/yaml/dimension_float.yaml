dimension: 2.0
target:
  - [0, 0]
  - [1, 0]
  - [0, 1]
edges:
  - [0, 1]
  - [1, 2]
  - [0, 2]
