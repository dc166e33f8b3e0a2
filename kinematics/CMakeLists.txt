# tissueq::kinematics — the layer between the controller's grasper positions
# and the drive axes: cartesian (one axis per plane coordinate) and rcm
# (port-constrained instruments: yaw, pitch, insertion, optional jaw).
# Core (no exceptions, no RTTI), rt only: the CAN backend, the sim plant and
# the safety supervisor all use this one layer.
tissueq_library(kinematics CORE
  SOURCES
    src/rcm.cpp
    src/arm_kinematics.cpp
  DEPS tissueq::rt)
