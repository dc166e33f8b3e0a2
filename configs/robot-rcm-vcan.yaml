# tissueq run --config configs/robot-rcm-vcan.yaml --policy POLICY.json --out DIR
#
# configs/robot-vcan.yaml with port-constrained (RCM) instruments: six
# emulated CiA 402 drives (tissueq-drive-emu --iface vcan0 --nodes 1-6) are
# grasper 1's yaw, pitch, insertion and grasper 2's; the kinematics layer
# turns the controller's grasper positions into their joints and their
# feedback back into tip positions (docs/hal_can.md "RCM instruments"). A sim
# plant watches the tips and its rendered frames are the camera. The fields
# of arm.kinematics and the angular axes are explained in
# configs/robot-rcm-example.yaml and docs/run.md.
scene: ../scenes/c1.yaml

arm:
  backend: can
  iface: vcan0
  bitrate: 1000000
  # 10 ms: under qemu TCG the emulator and the controller stall for several ms
  # at a time (tests/hil/test_hil_can_arm.cpp measured 6 TPDOs missed in a row
  # at 2 ms). A robot PC runs 2 ms (see robot-example.yaml).
  period_us: 10000
  heartbeat_ms: 20
  heartbeat_timeout_us: 500000
  max_missed_tpdo: 5
  following_error_window: 2000
  sdo_timeout_us: 500000
  boot_timeout_us: 20000000
  enable_timeout_us: 5000000
  shutdown_timeout_us: 5000000
  # The emulator's minimal and write-only-mode personalities have no 0x60C2
  # (tissueq-drive-emu --profile, docs/hal_can.md): they run on the SYNC period.
  allow_sync_only: true
  # The ports: 6 cm above the tissue (z = 0), 3 cm outside each grasper's
  # rest point of scenes/c1.yaml ((36, 48) and (60, 48) mm); the tips move in
  # the graspers' plane, 2 mm above the tissue (workspace.grasper_height_m).
  kinematics:
    type: rcm
    instruments:
      - { port_m: [0.006, 0.048, 0.062], plane_z_m: 0.002, yaw_deg: [-60, 60],
          pitch_deg: [-60, 60], insertion_m: [0.02, 0.20], near_port_m: 0.01 }
      - { port_m: [0.090, 0.048, 0.062], plane_z_m: 0.002, yaw_deg: [-60, 60],
          pitch_deg: [-60, 60], insertion_m: [0.02, 0.20], near_port_m: 0.01 }
  # The emulated drives boot at 0 counts; the offsets put 0 counts at the rest
  # pose: yaw +-0.46365 rad (atan(30/60)), pitch 0, insertion 67.082 mm.
  # 1 count = 10 urad (yaw, pitch) or 1 um (insertion).
  axes:
    - { node: 1, counts_per_rad: 100000, offset_counts: -46365, min_rad: -1.0, max_rad: 1.0 }
    - { node: 2, counts_per_rad: 100000, offset_counts: 0, min_rad: -1.0, max_rad: 1.0 }
    - { node: 3, counts_per_m: 1000000, offset_counts: -67082, min_m: 0.02, max_m: 0.20 }
    - { node: 4, counts_per_rad: 100000, offset_counts: 46365, min_rad: -1.0, max_rad: 1.0 }
    - { node: 5, counts_per_rad: 100000, offset_counts: 0, min_rad: -1.0, max_rad: 1.0 }
    - { node: 6, counts_per_m: 1000000, offset_counts: -67082, min_m: 0.02, max_m: 0.20 }

camera:
  backend: sim   # the plant watching the drives, rendered at 30 frames/s
  fps: 30
  # Under qemu TCG one frame takes about a second to render and the plant
  # steps about 30 times slower than real time, so a decision waits several
  # seconds for the frame of the settled tissue (docs/run.md); on a PC 1 s.
  observation_timeout_s: 60

policy:
  mode: greedy   # the policy file comes from --policy

realtime:
  priority: 80
  cpu: -1
  # No mlockall in the VM: locking every mapping reads the whole of Mesa's and
  # LLVM's shared libraries over 9p, which took about 4 minutes under TCG (the
  # loop started that late). A robot PC locks memory (robot-example.yaml).
  lock_memory: false
  require_realtime: false   # CI has no rtprio rights: warn, run anyway
