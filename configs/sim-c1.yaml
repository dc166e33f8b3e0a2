# tissueq run --config configs/sim-c1.yaml --policy POLICY.json --out DIR
#
# The realtime executor on the simulated plant: the same controller, threads
# and outputs as on a robot, with the sim arm (the plant stepped in wall time
# in its own thread) and the sim camera (the plant rendered at 30 frames/s).
# Compare with `tissueq test` (lockstep, simulated time) on the same scene.
scene: ../scenes/c1.yaml

arm:
  backend: sim

camera:
  backend: sim
  fps: 30

policy:
  mode: greedy

realtime:
  priority: 80
  lock_memory: true
  require_realtime: false
  period_us: 1000   # the plant's step (tissue.time_step_s = 1 ms)
