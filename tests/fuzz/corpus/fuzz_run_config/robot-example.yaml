
scene: ../scenes/c1.yaml   # CHANGE: a scene whose desired.pixels are your IDPs

arm:
  backend: can             # can: SocketCAN drives; sim: the simulated plant
  iface: can0              # CHANGE if needed: ip link set can0 type can bitrate 1000000 restart-ms 100
  bitrate: 1000000         # bit/s of the bus (the bus-load check uses it)
  period_us: 2000
  heartbeat_ms: 20               # each drive's heartbeat producer time (0x1017)
  heartbeat_timeout_us: 60000    # a drive silent this long: safe stop (> heartbeat_ms)
  max_missed_tpdo: 2             # consecutive SYNCs without a drive's TPDO1 tolerated
  following_error_window: 2000   # 0x6065, counts: beyond it the drive flags a following error
  sdo_timeout_us: 100000         # per SDO transfer during set-up
  boot_timeout_us: 5000000       # waiting for every drive's boot-up or heartbeat
  enable_timeout_us: 2000000     # the CiA 402 enable sequence
  shutdown_timeout_us: 1000000   # quick stop + disable voltage acknowledgements
  master_node: 127               # 1..127, not a drive's id
  master_heartbeat_ms: 10        # 0 turns the master's heartbeat off
  master_heartbeat_timeout_ms: 0 # the drives' consumer time; 0: same as heartbeat_timeout_us
  allow_sync_only: false
  require_drive_supervision: false
  axes:
    - { node: 1, counts_per_m: 1000000, sign: 1,  offset_counts: -36000, min_m: 0.0, max_m: 0.096 }  # CHANGE
    - { node: 2, counts_per_m: 1000000, sign: 1,  offset_counts: -48000, min_m: 0.0, max_m: 0.096 }  # CHANGE
    - { node: 3, counts_per_m: 1000000, sign: -1, offset_counts: 60000,  min_m: 0.0, max_m: 0.096 }  # CHANGE
    - { node: 4, counts_per_m: 1000000, sign: 1,  offset_counts: -48000, min_m: 0.0, max_m: 0.096 }  # CHANGE

camera:
  backend: v4l2            # v4l2: a device; video: a file; images: a PNG folder; sim: the plant
  device: /dev/video0      # CHANGE: the camera looking at the tissue
  fps: 30
  initial_ttp_px: [[300, 220], [350, 260]]   # CHANGE

policy:
  mode: greedy
  file: ../policy.json     # CHANGE, or give --policy
  actions: 200             # most decisions of the episode (default: the scene's N_action)

realtime:
  priority: 80             # SCHED_FIFO priority of the tq-rt thread (0: SCHED_OTHER)
  cpu: 2                   # CHANGE: pin tq-rt to an isolated CPU (isolcpus=2); -1: no pinning
  lock_memory: true        # mlockall: no page faults in the cycle
  require_realtime: true   # a refused right (rtprio, memlock) is an error on a robot

tracker:
  min_area_fraction: 0.45
  min_fill_fraction: 0.5
