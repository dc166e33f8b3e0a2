tissueq_test(test_hal_can
  SOURCES test_axis_config.cpp test_can_master.cpp test_can_master_faults.cpp
          test_can_master_heartbeat.cpp test_can_master_interop.cpp
          test_can_master_refusals.cpp test_can_master_eds.cpp test_can_master_rcm.cpp
          test_can_master_jaw.cpp
  DEPS tissueq::hal_can tissueq::firmware_if tissueq::firmware_if_eds tissueq_alloc_guard)
target_compile_definitions(test_hal_can PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tissueq_test(test_hal_can_log
  SOURCES test_can_log.cpp
  DEPS tissueq::hal_can_log)
tissueq_test(test_hal_can_scan
  SOURCES test_bus_scanner.cpp test_scan_verdict.cpp test_scan_verdict_eds.cpp
  DEPS tissueq::hal_can tissueq::firmware_if tissueq::firmware_if_eds tissueq_alloc_guard)
target_compile_definitions(test_hal_can_scan PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
