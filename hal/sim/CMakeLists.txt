# tissueq::hal_sim — Arm and Camera backends over the simulated plant (sim/),
# and the plant as rt::SimulatedTime for the lockstep executor. The cycle
# path (advance, read, write, quick_stop) is real-time safe; building and
# grab() (OSMesa rendering) are not.
tissueq_library(hal_sim CORE
  SOURCES
    src/sim_plant.cpp
    src/sim_arm.cpp
    src/sim_camera.cpp
  DEPS tissueq::hal tissueq::sim)
