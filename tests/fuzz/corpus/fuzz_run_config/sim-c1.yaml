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
