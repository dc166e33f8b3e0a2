# The geometry figure of docs/hal_can.md ("RCM instruments and N axes"):
# scenes/c1-rcm.yaml seen from the side and above, so that both shafts show
# running from the jaw heads through their ports (6 cm above the tissue).
#   build/bin/tissueq render --scene docs/data/rcm-side-view.yaml --out docs/img/rcm_geometry.png
name: c1-rcm-side-view
tissue:
  nodes: [25, 25, 1]          # the paper's 25 x 25 x 1 GEL sheet
  spacing_m: 0.004            # 96 mm x 96 mm
  node_mass_kg: 0.001
  stiffness_n_per_m: 5        # structural links
  shear_stiffness_n_per_m: 5
  bending_stiffness_n_per_m: 1
  damping: 20                 # k_dpos, 1/s: settles within an action's 0.2 s
  fixed: lateral
graspers:                     # jaws hold 3 x 3 nodes; the TGP follows ~78 %
  - { node: [9, 12],  spring_n_per_m: 60,
      port_m: [0.0032, 0.048, 0.062] }
  - { node: [15, 12], spring_n_per_m: 60,
      port_m: [0.0928, 0.048, 0.062] }
targets:
  - { node: [9, 9],   radius_m: 0.002 }
  - { node: [13, 15], radius_m: 0.002 }
desired:
  from_grasper_offsets_m: [[0.008, -0.006], [-0.004, 0.008]]
camera:
  position_m: [0.048, -0.13, 0.09]
  look_at_m: [0.048, 0.048, 0.03]
  up: [0, 0, 1]
  fov_y_deg: 40
  resolution: [800, 600]
actions: { step_m: 0.001, move_s: 0.05, settle_s: 0.15 }
training: { episodes: 10, actions_per_episode: 200, gamma: 0.9, success_reward: 0.08 }
