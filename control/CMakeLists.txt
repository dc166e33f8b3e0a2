# tissueq::control — the periodic real-time loop and what runs in it.
# Core (no exceptions, no RTTI): executors, histograms, mailbox, ring, cycle code.
tissueq_library(control CORE
  SOURCES
    src/action_mapper.cpp
    src/controller.cpp
    src/latency_histogram.cpp
    src/lockstep_executor.cpp
    src/observation.cpp
    src/realtime_executor.cpp
    src/safety.cpp
    src/setpoint_shaper.cpp
  DEPS tissueq::hal tissueq::learning Threads::Threads)
