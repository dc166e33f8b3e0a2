# tissueq run --config configs/robot-vcan.yaml --policy POLICY.json --out DIR
#
# Four emulated CiA 402 drives (tissueq-drive-emu --iface vcan0 --nodes 1-4)
# carry the graspers; a sim plant watches their actual positions (TPDO1) and
# its rendered frames are the camera. This is the HIL closed loop of
# tests/hil (in the qemu VM), and a way to try the whole robot path on a PC
# with vcan (sudo ip link add dev vcan0 type vcan && sudo ip link set up vcan0).
# Every field is explained in configs/robot-example.yaml and docs/run.md.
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
  # The emulated drives boot at 0 counts; the offsets put 0 counts at the
  # graspers' rest points of scenes/c1.yaml (grasped nodes (9, 12) and
  # (15, 12) at 4 mm spacing: (36, 48) mm and (60, 48) mm), 1 count = 1 um.
  axes:
    - { node: 1, counts_per_m: 1000000, sign: 1, offset_counts: -36000, min_m: 0.0, max_m: 0.096 }
    - { node: 2, counts_per_m: 1000000, sign: 1, offset_counts: -48000, min_m: 0.0, max_m: 0.096 }
    - { node: 3, counts_per_m: 1000000, sign: 1, offset_counts: -60000, min_m: 0.0, max_m: 0.096 }
    - { node: 4, counts_per_m: 1000000, sign: 1, offset_counts: -48000, min_m: 0.0, max_m: 0.096 }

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
