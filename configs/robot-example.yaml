# An example configuration for a real grasper arm: four CiA 402 drives in
# Cyclic Synchronous Position mode on can0, a camera at /dev/video0.
#
#   tissueq run --config configs/robot-example.yaml --policy policy.json --out run1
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
  # Servo period = SYNC interval = 0x60C2 interpolation period. 2 ms (500 Hz):
  # four CSP axes need 48.8 % of a 1 Mbit/s bus (worst-case stuffing); 1 ms
  # would need 97.5 % and is refused (the budget is 70 %, firmware_if/bus_load.hpp).
  # `tissueq run` prints the load at start and refuses a period above the budget.
  period_us: 2000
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
  # One entry per axis, in this order: grasper 1 x, grasper 1 y, grasper 2 x,
  # grasper 2 y (robot base frame, metres). For each:
  #   node           CANopen node id (1..127)
  #   counts_per_m   drive position counts per metre of grasper travel
  #   sign           +1 or -1: the drive's positive direction vs. the base-frame axis
  #   offset_counts  drive counts at 0 m:  counts = offset_counts + sign * metres * counts_per_m
  #   min_m, max_m   travel of the axis (also written to the drive, 0x607D)
  #   expect         optional {vendor_id, product_code, revision} (0x1018:1..3,
  #                  decimal or 0x hex): start-up refuses another drive; fields
  #                  left out, and the whole map by default, are not compared
  #   eds            optional path to the drive's EDS or DCF (CiA 306), relative
  #                  to this file's folder: start-up then reads and writes only
  #                  the objects the file declares, refuses before any SDO a
  #                  drive whose file has no CSP bit in 0x6502 or a needed
  #                  object read-only, and uses a fixed (const) PDO mapping as
  #                  declared; the file's warnings are printed, not fatal.
  #                  e.g. { node: 1, ..., eds: eds/drive1.dcf }
  # The graspers must stand at the scene's rest points (the grasped nodes'
  # positions) when the run starts: an episode refuses to start when an arm is
  # farther than the safety stretch cap (16 mm) from them.
  axes:
    - { node: 1, counts_per_m: 1000000, sign: 1,  offset_counts: -36000, min_m: 0.0, max_m: 0.096 }  # CHANGE
    - { node: 2, counts_per_m: 1000000, sign: 1,  offset_counts: -48000, min_m: 0.0, max_m: 0.096 }  # CHANGE
    - { node: 3, counts_per_m: 1000000, sign: -1, offset_counts: 60000,  min_m: 0.0, max_m: 0.096 }  # CHANGE
    - { node: 4, counts_per_m: 1000000, sign: 1,  offset_counts: -48000, min_m: 0.0, max_m: 0.096 }  # CHANGE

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
