# An example configuration for a surgical arm of the Raven II / dVRK PSM
# class: two port-constrained (RCM) instruments, each moved by three CiA 402
# drives in Cyclic Synchronous Position mode (yaw and pitch about the port,
# insertion through it) on can0, and a camera at /dev/video0. The controller
# plans grasper-tip positions in the plane of the scene; the kinematics layer
# (kinematics/arm_kinematics.hpp, docs/hal_can.md "RCM instruments and N axes") turns
# them into joint positions and the drives' feedback back into tip positions.
#
#   tissueq run --config configs/robot-rcm-example.yaml --policy policy.json --out run1
#
# Everything but arm.kinematics, arm.period_us and arm.axes is as in
# configs/robot-example.yaml (the four-drive gantry), whose comments hold.
#
# Copy it, then change every value marked CHANGE for your arm. Relative paths
# are relative to this file's folder. Unknown fields are errors (a typo never
# passes silently); every error names this file, the line and the field.
# docs/run.md is the reference; docs/deployment.md brings up can0 and the
# real-time rights.

# The scene: the IDPs (desired.pixels for a real camera: the image points the
# TTPs must reach), the learner's timing (actions: step_m, move_s, settle_s;
# training: budget, gamma, success_reward) and the workspace box. The tissue
# and camera sections of the scene are the simulation's; with a real camera
# only its resolution must match the camera's frames.
scene: ../scenes/c1.yaml   # CHANGE: a scene whose desired.pixels are your IDPs

arm:
  backend: can             # can: SocketCAN drives; sim: the simulated plant
  iface: can0              # CHANGE if needed: ip link set can0 type can bitrate 1000000 restart-ms 100
  bitrate: 1000000         # bit/s of the bus (the bus-load check uses it)
  # Servo period = SYNC interval = 0x60C2 interpolation period. Six CSP
  # axes need 1435 bits per cycle with worst-case stuffing: at 2 ms that is
  # 71.8 % of 1 Mbit/s, over the 70 % budget, and refused; the shortest period
  # that fits is 2070 us with the master heartbeat (8 axes with jaws: 2733 us).
  # The loader names it: "6 axes need period_us >= 2070 at 1000000 bit/s".
  period_us: 2500
  heartbeat_ms: 20               # each drive's heartbeat producer time (0x1017)
  heartbeat_timeout_us: 60000    # a drive silent this long: safe stop (> heartbeat_ms)
  max_missed_tpdo: 2             # consecutive SYNCs without a drive's TPDO1 tolerated
  following_error_window: 2000   # 0x6065, counts: beyond it the drive flags a following error
  sdo_timeout_us: 100000         # per SDO transfer during set-up
  boot_timeout_us: 5000000       # waiting for every drive's boot-up or heartbeat
  enable_timeout_us: 2000000     # the CiA 402 enable sequence
  shutdown_timeout_us: 1000000   # quick stop + disable voltage acknowledgements
  # The master's own heartbeat (COB-id 0x700 + master_node), watched by every
  # drive through 0x1016:1: if this PC dies or hangs, the drives stop themselves
  # (EMCY 0x8130) after master_heartbeat_timeout_ms (0: heartbeat_timeout_us).
  master_node: 127               # 1..127, not a drive's id
  master_heartbeat_ms: 10        # 0 turns the master's heartbeat off
  master_heartbeat_timeout_ms: 0 # the drives' consumer time; 0: same as heartbeat_timeout_us
  # Drives differ (docs/hal_can.md "Drive personalities and interop"):
  # allow_sync_only: a drive without 0x60C2 (interpolation time period) runs on
  #   the SYNC period alone; false refuses it at start-up, naming this field.
  # require_drive_supervision: true refuses a drive without 0x1016 (it could not
  #   stop itself when this PC dies); false runs it and says so at start-up.
  allow_sync_only: false
  require_drive_supervision: false
  # The instruments: where each port (the remote centre of motion) is in the
  # robot base frame (the scene's frame: metres, z up from the tissue's top
  # surface), the plane its tip moves in, and its joint limits. The tip is
  #   tip = port + insertion * (sin(yaw) cos(pitch), sin(pitch), -cos(yaw) cos(pitch))
  # so yaw = pitch = 0 points the shaft straight down, yaw turns it toward +x,
  # pitch toward +y. A setpoint beyond a limit, or within near_port_m of the
  # port (where yaw and pitch are ill-conditioned), is refused with a safe stop
  # naming the grasper and the limit; at load, every point of the scene's
  # workspace box must be reachable (the safety supervisor checks it).
  kinematics:
    type: rcm                         # cartesian: the four-drive gantry (the default)
    instruments:
      - port_m: [-0.02, 0.048, 0.10]  # CHANGE: grasper 1's port, measured on your set-up
        plane_z_m: 0.002              # the tips' plane: 2 mm above the tissue
        yaw_deg: [-60, 60]            # CHANGE: the arm's outer yaw range
        pitch_deg: [-45, 45]          # CHANGE: outer pitch (inside (-90, 90))
        insertion_m: [0.03, 0.24]     # CHANGE: the instrument's insertion travel
        near_port_m: 0.02             # refuse tips closer than this to the port
        max_rate_deg_s: [60, 60]      # yaw, pitch velocity limits (checked per cycle)
        max_insertion_m_s: 0.05
        jaw: false                    # true: a fourth drive per instrument (see below)
      - port_m: [0.116, 0.048, 0.10]  # CHANGE: grasper 2's port
        plane_z_m: 0.002
        yaw_deg: [-60, 60]
        pitch_deg: [-45, 45]
        insertion_m: [0.03, 0.24]
        near_port_m: 0.02
        max_rate_deg_s: [60, 60]
        max_insertion_m_s: 0.05
  # One entry per drive, in this order: grasper 1 yaw, pitch, insertion
  # (jaw), then grasper 2's; 6 entries (7 or 8 with jaws), the loader says
  # which it expects. For yaw and pitch the units are radians:
  #   counts = offset_counts + sign * radians * counts_per_rad
  # with min_rad, max_rad the drive's travel (also written to 0x607D); for
  # insertion (and x, y of a gantry) metres: counts_per_m, min_m, max_m.
  #   offset_counts  the joint's zero offset: the drive counts at joint 0
  #                  (shaft vertical, or the port for insertion)
  #   sign           +1 or -1: the drive's positive direction vs. the joint's
  # e.g. a 4096-line encoder (16384 counts/rev) behind a 100:1 gear is
  # 16384 * 100 / (2 pi) = 260763 counts/rad; a 2 mm lead screw with the same
  # encoder 8.192e6 counts/m. The drives' travel must hold the joint limits
  # above (a joint limit is refused before a drive's travel is reached).
  # The tips must stand at the scene's rest points when the run starts.
  axes:
    - { node: 1, counts_per_rad: 260763, sign: 1,  offset_counts: 0,       min_rad: -1.1, max_rad: 1.1 }   # CHANGE
    - { node: 2, counts_per_rad: 260763, sign: -1, offset_counts: 0,       min_rad: -0.8, max_rad: 0.8 }   # CHANGE
    - { node: 3, counts_per_m: 8192000,  sign: 1,  offset_counts: -245760, min_m: 0.03,   max_m: 0.24 }    # CHANGE
    - { node: 4, counts_per_rad: 260763, sign: -1, offset_counts: 0,       min_rad: -1.1, max_rad: 1.1 }   # CHANGE
    - { node: 5, counts_per_rad: 260763, sign: -1, offset_counts: 0,       min_rad: -0.8, max_rad: 0.8 }   # CHANGE
    - { node: 6, counts_per_m: 8192000,  sign: 1,  offset_counts: -245760, min_m: 0.03,   max_m: 0.24 }    # CHANGE
  # With jaws (jaw: true above, period_us >= 2733): a jaw entry after each
  # insertion, in the jaw's own unit with the linear keys, e.g. radians of
  # jaw opening,
  #   - { node: 4, counts_per_m: 260763, offset_counts: 0, min_m: 0.0, max_m: 1.2 }
  # (the nodes after it shift by one) and the jaw commands (docs/hal_can.md
  # "Jaw axes"): closed before the first episode on a ramp of `speed`,
  # held through safe stops and the shutdown, opened only at a clean end
  # with open_at_end: true (never after a fault stop).
  # jaw:
  #   closed: 0.05          # the grip: set it to the tissue, not beyond
  #   open: 0.8
  #   speed: 0.5            # per second
  #   tolerance: 0.002      # closed/open reached within this
  #   close_timeout_s: 5
  #   open_at_end: false

camera:
  backend: v4l2            # v4l2: a device; video: a file; images: a PNG folder; sim: the plant
  device: /dev/video0      # CHANGE: the camera looking at the tissue
  # fps paces video files and image folders (a device gives its own rate).
  fps: 30
  # Where the TTPs are in the first frame, in pixels [u (column), v (row)]
  # (as a surgeon clicks them): the tracker starts from here and the learner
  # uses them until a TTP is first seen. Required for every camera but sim.
  initial_ttp_px: [[300, 220], [350, 260]]   # CHANGE

policy:
  # greedy: execute a trained policy (policy.json, --policy overrides file)
  # until the paper's stop feature holds or `actions` decisions; train: learn
  # on the arm (seed, episodes, actions) and write policy.json in --out.
  mode: greedy
  file: ../policy.json     # CHANGE, or give --policy
  actions: 200             # most decisions of the episode (default: the scene's N_action)

realtime:
  priority: 80             # SCHED_FIFO priority of the tq-rt thread (0: SCHED_OTHER)
  cpu: 2                   # CHANGE: pin tq-rt to an isolated CPU (isolcpus=2); -1: no pinning
  lock_memory: true        # mlockall: no page faults in the cycle
  require_realtime: true   # a refused right (rtprio, memlock) is an error on a robot

# The tracker's validity thresholds (the values tissueq train/test use);
# lower them if an oblique camera makes far TTPs look hidden.
tracker:
  min_area_fraction: 0.45
  min_fill_fraction: 0.5
