dimension: 2
target:
  - &origin [0, 0]
  - [1, 0]
  - [0, 1]
initial:
  - *origin
  - [1, 0]
  - [0, 1]
edges:
  - [0, 1]
  - [1, 2]
  - [0, 2]
