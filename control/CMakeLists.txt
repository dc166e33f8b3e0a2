# tissueq::control — the periodic real-time loop and what runs in it.
# Core (no exceptions, no RTTI): the controller, its cycle parts and the executors.
tissueq_library(control CORE
  SOURCES
    src/action_mapper.cpp
    src/controller.cpp
    src/lockstep_executor.cpp
    src/realtime_executor.cpp
    src/safety.cpp
    src/setpoint_shaper.cpp
  DEPS tissueq::hal tissueq::kinematics tissueq::learning Threads::Threads)
