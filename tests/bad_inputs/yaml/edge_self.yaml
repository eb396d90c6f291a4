dimension: 2
target:
  - [0, 0]
  - [1, 0]
  - [0, 1]
edges:
  - [0, 1]
  - [2, 2]
