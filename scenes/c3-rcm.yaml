# C3 with port-constrained instruments (issue 16): scenes/c3.yaml, but
# each grasper is an RCM instrument whose shaft passes through a port 6 cm
# above its plane, placed on C3's drawn shaft at rest (lean 0.5 rad toward
# the scene's shaft azimuth), so the picture at rest is C3's. The arm moves in
# joint space (yaw, pitch, insertion) through the kinematics layer; the
# safety supervisor refuses setpoints beyond the joint limits.
name: c3-rcm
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
  - { node: [10, 9],  spring_n_per_m: 60,
      port_m: [0.0072, 0.036, 0.062] }
  - { node: [14, 15], spring_n_per_m: 60,
      port_m: [0.0888, 0.060, 0.062] }
targets:
  - { node: [12, 8],  radius_m: 0.002 }
  - { node: [12, 16], radius_m: 0.002 }
desired:
  from_grasper_offsets_m: [[-0.006, 0.014], [0.006, -0.014]]
camera:
  position_m: [0.048, -0.02, 0.12]
  look_at_m: [0.048, 0.044, 0.0]
  up: [0, 0, 1]
  fov_y_deg: 32
  resolution: [640, 480]
actions: { step_m: 0.001, move_s: 0.05, settle_s: 0.15 }
training: { episodes: 10, actions_per_episode: 200, gamma: 0.9, success_reward: 0.08 }
