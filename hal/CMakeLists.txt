# tissueq::hal — the hardware abstraction: the interfaces Arm and Camera and
# their types (header-only; Status and the clocks are tissueq::rt, below it).
# Backends live in sub-folders with their own targets:
#   sim/   tissueq::hal_sim   (the simulated plant, sim/)
#   can/   tissueq::hal_can   (SocketCAN CiA 402 drives, firmware_if/)
#   video/ tissueq::hal_video (OpenCV VideoCapture, image sequences)
tissueq_library(hal INTERFACE DEPS tissueq::rt)
foreach(backend sim can video)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${backend}/CMakeLists.txt)
    add_subdirectory(${backend})
  endif()
endforeach()
