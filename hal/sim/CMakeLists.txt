# tissueq::hal_sim — the Arm and Camera backends over the simulated plant
# (sim/), and the plant as rt::SimulatedTime for the lockstep executor:
#   lockstep  SimPlant + SimArm over DirectPlantPort + SimCamera (one thread)
#   threaded  PlantThread ("tq-plant") + SimArm over ThreadedPlantPort (tq-rt)
#             + PlantCamera (tq-vision)
# The cycle path (advance, the arm over either port, request_reset) is
# real-time safe; building, the plant thread and the cameras (OSMesa) are not.
tissueq_library(hal_sim CORE
  SOURCES
    src/sim_plant.cpp
    src/sim_arm.cpp
    src/sim_camera.cpp
    src/render_worker.cpp
    src/plant_thread.cpp
    src/plant_camera.cpp
  DEPS tissueq::hal tissueq::sim Threads::Threads)
