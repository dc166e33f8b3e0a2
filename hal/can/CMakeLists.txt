# tissueq::hal_can — hal::Arm over CiA 402 drives on SocketCAN.
# CanMaster is the pure part (frames in, frames out, time as an argument) and is
# what the unit tests drive against firmware_if::Drive; CanArm is the thin
# SocketCAN shell around it (non-blocking CAN_RAW, kernel filters, error frames).
tissueq_library(hal_can CORE
  SOURCES
    src/axis_config.cpp
    src/can_master.cpp
    src/can_master_cycle.cpp
    src/can_master_startup.cpp
    src/can_master_pdo.cpp
    src/can_master_text.cpp
    src/can_master_eds.cpp
    src/can_master_jaw.cpp
    src/jaw.cpp
    src/eds_plan.cpp
    src/can_arm.cpp
  DEPS tissueq::hal tissueq::kinematics tissueq::firmware_if tissueq::firmware_if_socketcan)
# The commissioning scan (`tissueq can scan`): pure like CanMaster.
target_sources(tissueq_hal_can PRIVATE src/bus_scanner.cpp src/scan_verdict.cpp
                                       src/scan_verdict_eds.cpp)

# tissueq::hal_can_log — the non-real-time writer of the frame log (a thread,
# stdio, exceptions): can-utils log files for `--can-log`. Not core.
tissueq_library(hal_can_log
  SOURCES src/can_log_writer.cpp
  DEPS tissueq::hal_can Threads::Threads)
