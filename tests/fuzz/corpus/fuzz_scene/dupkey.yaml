tissue:
  nodes: [25, 25, 1]
  nodes: [2, 2, 1]
