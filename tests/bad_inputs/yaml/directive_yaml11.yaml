%YAML 1.1
---
# Under YAML 1.1, 010 is 8; read as YAML 1.2 it would be 10.
dimension: 2
target: [[0, 0], [1, 0], [0, 1]]
edges: [[0, 1], [1, 2], [0, 2]]
leaders: [0, 010]
