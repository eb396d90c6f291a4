{"dimension": 2, "target": [[0, 0], [1, 0]], "edges": [[0, 1]], "gains": {"a": 1, "a": 2}}
