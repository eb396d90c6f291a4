# The formation of examples/cube.json in YAML (the same schema, the same
# rules): 8 agents on the cube [-1,1]^3, the complete graph K8.
# Read as YAML because the name ends in .yaml; anchors, aliases and tags are
# refused, and numbers follow the YAML 1.2 core schema.
name: "paper-V-cube: 8 agents on the cube [-1,1]^3, complete graph K8 (28 edges); initial positions exact dyadic, same centroid and scale as the target"
dimension: 3
target:
  - [-1, -1, -1]
  - [-1, -1, 1]
  - [-1, 1, -1]
  - [-1, 1, 1]
  - [1, -1, -1]
  - [1, -1, 1]
  - [1, 1, -1]
  - [1, 1, 1]
edges:
  - [0, 1]
  - [0, 2]
  - [0, 3]
  - [0, 4]
  - [0, 5]
  - [0, 6]
  - [0, 7]
  - [1, 2]
  - [1, 3]
  - [1, 4]
  - [1, 5]
  - [1, 6]
  - [1, 7]
  - [2, 3]
  - [2, 4]
  - [2, 5]
  - [2, 6]
  - [2, 7]
  - [3, 4]
  - [3, 5]
  - [3, 6]
  - [3, 7]
  - [4, 5]
  - [4, 6]
  - [4, 7]
  - [5, 6]
  - [5, 7]
  - [6, 7]
initial:
  - [-1.078125, -0.96875, -1.03125]
  - [-0.96875, -0.984375, 1.046875]
  - [-0.875, 1.125, -1.03125]
  - [-1.03125, 0.875, 0.953125]
  - [1.03125, -0.875, -0.953125]
  - [0.875, -1.125, 1.03125]
  - [0.96875, 0.984375, -1.046875]
  - [1.078125, 0.96875, 1.03125]
gains:
  a: 0.2
  b: 5
  h: 5
  T: 4
gamma: 0.5
