graspers:
  - { node: [99999999999, -1], spring_n_per_m: 1e999 }
