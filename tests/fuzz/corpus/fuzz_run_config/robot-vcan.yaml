scene: ../scenes/c1.yaml

arm:
  backend: can
  iface: vcan0
  bitrate: 1000000
  period_us: 10000
  heartbeat_ms: 20
  heartbeat_timeout_us: 500000
  max_missed_tpdo: 5
  following_error_window: 2000
  sdo_timeout_us: 500000
  boot_timeout_us: 20000000
  enable_timeout_us: 5000000
  shutdown_timeout_us: 5000000
  allow_sync_only: true
  axes:
    - { node: 1, counts_per_m: 1000000, sign: 1, offset_counts: -36000, min_m: 0.0, max_m: 0.096 }
    - { node: 2, counts_per_m: 1000000, sign: 1, offset_counts: -48000, min_m: 0.0, max_m: 0.096 }
    - { node: 3, counts_per_m: 1000000, sign: 1, offset_counts: -60000, min_m: 0.0, max_m: 0.096 }
    - { node: 4, counts_per_m: 1000000, sign: 1, offset_counts: -48000, min_m: 0.0, max_m: 0.096 }

camera:
  backend: sim   # the plant watching the drives, rendered at 30 frames/s
  fps: 30
  observation_timeout_s: 60

policy:
  mode: greedy   # the policy file comes from --policy

realtime:
  priority: 80
  cpu: -1
  lock_memory: false
  require_realtime: false   # CI has no rtprio rights: warn, run anyway
