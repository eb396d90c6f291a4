# a comment
%RESERVED some parameters
---
dimension: 2
target: [[0, 0], [1, 0]]
edges: [[0, 1]]
