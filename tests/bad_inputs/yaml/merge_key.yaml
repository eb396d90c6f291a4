dimension: 2
target:
  - [0, 0]
  - [1, 0]
  - [0, 1]
edges:
  - [0, 1]
  - [1, 2]
  - [0, 2]
gains:
  <<: {a: 0.2, b: 5}
  h: 5
  T: 4
