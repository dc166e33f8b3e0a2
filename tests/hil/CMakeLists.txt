# HIL tests on a real SocketCAN bus (vcan0). ctest runs the suite through
# run-in-vm.sh: natively where the kernel has vcan, otherwise in a qemu VM.
# A missing VM prerequisite fails the test (TISSUEQ_HIL_OPT_OUT=1 skips it).
# One VM at a time (RESOURCE_LOCK qemu_vm): two TCG guests on a 2-core host
# stall each other's vCPUs, and the fault cases time supervision in them.
add_executable(test_hil_canopen
  hil_support.cpp test_hil_codec.cpp test_hil_emulator.cpp test_hil_faults.cpp
  test_hil_rx_queue.cpp)
set_target_properties(test_hil_canopen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_hil_canopen PRIVATE tissueq::firmware_if_socketcan GTest::gtest
                                               GTest::gtest_main)
target_compile_definitions(test_hil_canopen PRIVATE
  TISSUEQ_DRIVE_EMU="$<TARGET_FILE:tissueq-drive-emu>")
add_dependencies(test_hil_canopen tissueq-drive-emu)
tissueq_warnings(test_hil_canopen)
add_test(NAME hil_canopen
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-in-vm.sh $<TARGET_FILE:test_hil_canopen>)
set_tests_properties(hil_canopen PROPERTIES LABELS hil RESOURCE_LOCK qemu_vm TIMEOUT 1200 SKIP_RETURN_CODE 77)

# hal_can::CanArm against four emulated drives, run the same way (VM if needed).
if(TARGET tissueq_hal_can)
  add_executable(test_hil_can_arm hil_support.cpp test_hil_can_arm.cpp test_hil_can_log.cpp)
  set_target_properties(test_hil_can_arm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(test_hil_can_arm PRIVATE tissueq::hal_can tissueq::hal_can_log
                                                 tissueq::firmware_if_socketcan
                                                 GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_hil_can_arm PRIVATE
    TISSUEQ_DRIVE_EMU="$<TARGET_FILE:tissueq-drive-emu>")
  add_dependencies(test_hil_can_arm tissueq-drive-emu)
  tissueq_warnings(test_hil_can_arm)
  # The smallest controller, for tests that kill one (test_hil_master_heartbeat).
  add_executable(tissueq-hil-hold can_arm_hold.cpp)
  set_target_properties(tissueq-hil-hold PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(tissueq-hil-hold PRIVATE tissueq::hal_can)
  tissueq_warnings(tissueq-hil-hold)
  target_sources(test_hil_can_arm PRIVATE test_hil_master_heartbeat.cpp test_hil_can_arm_faults.cpp)
  target_compile_definitions(test_hil_can_arm PRIVATE
    TISSUEQ_HIL_HOLD="$<TARGET_FILE:tissueq-hil-hold>")
  add_dependencies(test_hil_can_arm tissueq-hil-hold)
  add_test(NAME hil_can_arm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-in-vm.sh $<TARGET_FILE:test_hil_can_arm>)
  set_tests_properties(hil_can_arm PROPERTIES LABELS hil RESOURCE_LOCK qemu_vm TIMEOUT 1200 SKIP_RETURN_CODE 77)
endif()

# `tissueq run --config configs/robot-vcan.yaml`: the learner over CAN (the
# closed loop of issue 8) and the clean SIGINT stop, in the VM if needed. The
# VM (qemu TCG) ran both cases in 95 s (11 min on a host loaded to 8 with
# mlockall still on): the timeouts leave that margin (docs/run.md).
if(TARGET tissueq)
  find_package(nlohmann_json REQUIRED)
  add_executable(test_hil_run test_hil_run.cpp)
  set_target_properties(test_hil_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # hil_support.hpp for the VM tolerances (kVmMaxMissedTpdo).
  target_link_libraries(test_hil_run PRIVATE GTest::gtest nlohmann_json::nlohmann_json
    tissueq::firmware_if_socketcan)
  target_compile_definitions(test_hil_run PRIVATE
    TISSUEQ_DRIVE_EMU="$<TARGET_FILE:tissueq-drive-emu>" TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
    TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_hil_run tissueq-drive-emu tissueq)
  tissueq_warnings(test_hil_run)
  add_test(NAME hil_run_closed_loop
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil-run-closed-loop.sh $<TARGET_FILE:tissueq>
            $<TARGET_FILE:test_hil_run> ${PROJECT_SOURCE_DIR} --gtest_filter=HilRun.*)
  set_tests_properties(hil_run_closed_loop PROPERTIES LABELS hil RESOURCE_LOCK qemu_vm TIMEOUT 1800 SKIP_RETURN_CODE 77
    ENVIRONMENT TISSUEQ_VM_TIMEOUT=1500)
  # configs/robot-rcm-vcan.yaml (issue 16): the same policy over six emulated
  # drives, two RCM instruments, the kinematics between (docs/hal_can.md).
  add_test(NAME hil_run_rcm_closed_loop
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil-run-closed-loop.sh $<TARGET_FILE:tissueq>
            $<TARGET_FILE:test_hil_run> ${PROJECT_SOURCE_DIR} --gtest_filter=HilRunRcm*)
  set_tests_properties(hil_run_rcm_closed_loop PROPERTIES LABELS hil RESOURCE_LOCK qemu_vm TIMEOUT 1800
    SKIP_RETURN_CODE 77 ENVIRONMENT TISSUEQ_VM_TIMEOUT=1500)
endif()

# Each emulator injection through `tissueq run` ends in a safe stop (docs/hal_can.md).
# Trains the C1 policy on the host, then the VM: about 6.5 minutes of VM.
if(TARGET tissueq)
  add_executable(test_hil_run_faults hil_support.cpp test_hil_run_faults.cpp)
  set_target_properties(test_hil_run_faults PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(test_hil_run_faults PRIVATE tissueq::firmware_if_socketcan GTest::gtest
                                                    nlohmann_json::nlohmann_json)
  target_compile_definitions(test_hil_run_faults PRIVATE
    TISSUEQ_DRIVE_EMU="$<TARGET_FILE:tissueq-drive-emu>" TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
    TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_hil_run_faults tissueq-drive-emu tissueq)
  tissueq_warnings(test_hil_run_faults)
  add_test(NAME hil_run_faults
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil-run-faults.sh $<TARGET_FILE:tissueq>
            $<TARGET_FILE:test_hil_run_faults> ${PROJECT_SOURCE_DIR})
  set_tests_properties(hil_run_faults PROPERTIES LABELS hil RESOURCE_LOCK qemu_vm TIMEOUT 1800 SKIP_RETURN_CODE 77
    ENVIRONMENT TISSUEQ_VM_TIMEOUT=1500)
endif()

# `tissueq can scan` on a four-personality bus and on one it must refuse.
if(TARGET tissueq)
  add_test(NAME hil_can_scan
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-in-vm.sh ${CMAKE_CURRENT_SOURCE_DIR}/hil-can-scan.sh
            $<TARGET_FILE:tissueq> $<TARGET_FILE:tissueq-drive-emu> ${PROJECT_SOURCE_DIR})
  set_tests_properties(hil_can_scan PROPERTIES LABELS hil RESOURCE_LOCK qemu_vm TIMEOUT 900
    SKIP_RETURN_CODE 77)
endif()

# The interop matrix (issue 14 item 6): every drive personality through
# `tissueq run` and the emulator in the VM, a mixed bus, the minimal
# personality's C1 episode (docs/hal_can.md "Interop matrix in the VM").
# One VM boot per ctest case; the figures are its "[matrix]" lines. The matrix
# runs on the `images` camera (C1's rest frame rendered on the host), so a run
# costs the bus and `tissueq run`'s start-up, not the sim plant's OSMesa render
# under qemu TCG; hil_interop_minimal keeps the sim plant (its episode must
# reach success). Measured at host load 10-11: docs/hal_can.md.
if(TARGET tissueq)
  add_executable(test_hil_interop hil_support.cpp interop_log.cpp interop_run.cpp
                                  interop_checks.cpp test_hil_interop_log.cpp test_hil_interop_matrix.cpp
                                  test_hil_interop_bus.cpp)
  set_target_properties(test_hil_interop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(test_hil_interop PRIVATE tissueq::firmware_if_socketcan GTest::gtest
                                                 nlohmann_json::nlohmann_json)
  target_compile_definitions(test_hil_interop PRIVATE
    TISSUEQ_DRIVE_EMU="$<TARGET_FILE:tissueq-drive-emu>" TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
    TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_hil_interop tissueq-drive-emu tissueq)
  tissueq_warnings(test_hil_interop)
  add_test(NAME hil_interop_matrix
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil-run-interop.sh $<TARGET_FILE:tissueq>
            $<TARGET_FILE:test_hil_interop> ${PROJECT_SOURCE_DIR}
            --gtest_filter=HilInteropLog.*:*InteropMatrix*:InteropMixed*)
  set_tests_properties(hil_interop_matrix PROPERTIES LABELS hil RESOURCE_LOCK qemu_vm TIMEOUT 3600 SKIP_RETURN_CODE 77
    ENVIRONMENT TISSUEQ_VM_TIMEOUT=3300)
  add_test(NAME hil_interop_minimal
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil-run-interop.sh $<TARGET_FILE:tissueq>
            $<TARGET_FILE:test_hil_interop> ${PROJECT_SOURCE_DIR} --gtest_filter=InteropMinimal*)
  set_tests_properties(hil_interop_minimal PROPERTIES LABELS hil RESOURCE_LOCK qemu_vm TIMEOUT 1800 SKIP_RETURN_CODE 77
    ENVIRONMENT TISSUEQ_VM_TIMEOUT=1500)
endif()
