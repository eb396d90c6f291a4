dimension: 2
target: !points
  - [0, 0]
  - [1, 0]
edges:
  - [0, 1]
  - [1, 2]
  - [0, 2]
