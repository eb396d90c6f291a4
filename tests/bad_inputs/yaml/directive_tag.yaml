%TAG !f! tag:example.com,2024:
---
dimension: 2
target: [[0, 0], [1, 0]]
edges: [[0, 1]]
