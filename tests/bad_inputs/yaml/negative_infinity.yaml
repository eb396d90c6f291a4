dimension: 2
target:
  - [0, 0]
  - [1, -.Inf]
edges:
  - [0, 1]
  - [1, 2]
  - [0, 2]
