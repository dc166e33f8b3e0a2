tissueq_test(test_firmware_if_codec
  SOURCES test_codec.cpp test_sdo.cpp test_cia402.cpp test_bus_load.cpp
  DEPS tissueq::firmware_if)
