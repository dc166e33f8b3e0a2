tissueq_test(test_firmware_if_codec
  SOURCES test_codec.cpp test_sdo.cpp test_cia402.cpp test_bus_load.cpp test_axis_supervisor.cpp
          test_pdo_layout.cpp test_rx_queue.cpp
  DEPS tissueq::firmware_if tissueq_alloc_guard)
tissueq_test(test_firmware_if_drive
  SOURCES test_drive.cpp test_drive_consumer.cpp test_drive_injections.cpp test_master.cpp
          test_drive_personality.cpp
  DEPS tissueq::firmware_if tissueq_alloc_guard)
if(TARGET tissueq_drive_emu_options)
  tissueq_test(test_drive_emu_options SOURCES test_drive_emu_options.cpp
    DEPS tissueq_drive_emu_options)
endif()
tissueq_test(test_firmware_if_eds
  SOURCES test_eds.cpp test_eds_files.cpp
  DEPS tissueq::firmware_if_eds tissueq::firmware_if)
target_compile_definitions(test_firmware_if_eds PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tissueq_test(test_firmware_if_sdo_upload SOURCES test_sdo_upload.cpp DEPS tissueq::firmware_if)
