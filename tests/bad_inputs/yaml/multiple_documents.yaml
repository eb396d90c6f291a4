dimension: 2
target:
  - [0, 0]
  - [1, 0]
  - [0, 1]
edges:
  - [0, 1]
  - [1, 2]
  - [0, 2]
initial:
  - [0, 0.1]
  - [1, 0]
  - [0, 1]
gains:
  a: 0.2
  b: 5
  h: 5
  T: 4
gamma: 0.2
---
dimension: 2
target:
  - [0, 0]
  - [1, 0]
  - [0, 1]
edges:
  - [0, 1]
  - [1, 2]
  - [0, 2]
initial:
  - [0, 0.1]
  - [1, 0]
  - [0, 1]
gains:
  a: 0.2
  b: 5
  h: 5
  T: 4
gamma: 0.2
