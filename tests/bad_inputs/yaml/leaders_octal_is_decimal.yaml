dimension: 2
target:
  - [0, 0]
  - [1, 0]
  - [0, 1]
edges:
  - [0, 1]
  - [1, 2]
  - [0, 2]
leaders: [0, 010]
