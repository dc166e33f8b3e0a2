scene: s.yaml
arm:
  backend: can
  iface: vcan0
  period_us: 3000
  kinematics:
    type: rcm
    instruments:
      - { port_m: [0.006, 0.048, 0.062], plane_z_m: 0.002, jaw: true }
      - { port_m: [0.090, 0.048, 0.062], plane_z_m: 0.002, jaw: true }
  axes:
    - { node: 1, counts_per_rad: 100000 }
    - { node: 2, counts_per_rad: 100000 }
    - { node: 3, counts_per_m: 1000000, min_m: 0.02, max_m: 0.2 }
    - { node: 4, counts_per_m: 100000, min_m: 0.0, max_m: 1.0 }
    - { node: 5, counts_per_rad: 100000 }
    - { node: 6, counts_per_rad: 100000 }
    - { node: 7, counts_per_m: 1000000, min_m: 0.02, max_m: 0.2 }
    - { node: 8, counts_per_m: 100000, min_m: 0.0, max_m: 1.0 }
  jaw: { closed: 0.05, open: 0.6, speed: 1.0, tolerance: 0.002, close_timeout_s: 3, open_at_end: true }
camera: { backend: sim }
