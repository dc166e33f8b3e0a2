# firmware_if: the CANopen CiA 301/402 wire contract with the grasper arm.
# tissueq::firmware_if is pure (no sockets, clocks or allocation) and real-time
# core; tissueq::firmware_if_socketcan is the small Linux SocketCAN transport the
# drive emulator and the HIL tests use (not core: it does system calls).
tissueq_library(firmware_if CORE
  SOURCES
    src/codec.cpp
    src/sdo.cpp
    src/cia402.cpp
    src/bus_load.cpp
    src/object_dictionary.cpp
    src/drive.cpp
    src/drive_od.cpp
    src/personality.cpp
    src/pdo_layout.cpp
    src/pdo_reader.cpp
    src/sdo_abort.cpp
    src/drive_pdo.cpp
    src/master.cpp
    src/axis_supervisor.cpp)

tissueq_library(firmware_if_socketcan
  SOURCES src/socketcan.cpp
  DEPS tissueq::firmware_if)
