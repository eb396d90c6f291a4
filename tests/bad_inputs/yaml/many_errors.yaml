dimension: 2
target:
  - [0, 0]
  - [1, x]
  - [0, 1]
  - [2, 2]
edges: [[0, 1], [1, 7], [2, 2], [0, 1.5], [1, 0]]
leaders: [0, 9]
gains: {a: -1, b: 0, h: "5", T: 4, c: 1}
gamma: -0.5
